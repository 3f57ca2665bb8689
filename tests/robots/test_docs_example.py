"""docs/own-robot.md's boxes-only gripper loads as the page writes it."""

from __future__ import annotations

import re
from pathlib import Path

from gracelang.robots import load_robot

PAGE = Path(__file__).parents[2] / "docs" / "own-robot.md"


def test_the_boxes_only_example_loads(tmp_path: Path) -> None:
    blocks = re.findall(r"```toml\n(.*?)```", PAGE.read_text(encoding="utf-8"), re.S)
    example = next(block for block in blocks if 'name = "panda_wide"' in block)
    path = tmp_path / "panda_wide.toml"
    path.write_text(example, encoding="utf-8")
    robot = load_robot(path)
    assert robot.name == "panda_wide" and robot.gripper.urdf is None
    assert robot.gripper.max_opening == 0.14
