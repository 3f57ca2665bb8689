"""A gripper no URDF knows, made of boxes (a 14 cm stroke), on the Panda's arm: the test
robot for "a description alone is enough"."""

from __future__ import annotations

from pathlib import Path

from gracelang.robots.shipped import path_of

BOX_GRIPPER = """
[gripper]
grasp_frame = { xyz = [0.0, 0.0, 0.01] }
tcp_depth = 0.15
fingertip_depth = 0.16
max_opening = 0.14
pregrasp_distance = 0.06
collision_padding = 0.002
closing_force = 60.0
finger = { mount_depth = 0.06, length = 0.10, thickness = 0.02, width = 0.03 }
pad = { length = 0.03, width = 0.03 }
palm = { center = [0.0, 0.0, 0.03], half_extents = [0.11, 0.04, 0.03] }

[[gripper.joints]]
name = "stroke"
open = 0.07
closed = 0.0
"""


def panda_arm() -> str:
    """The shipped Panda description up to its gripper: the arm's tables."""
    panda = path_of("panda").read_text(encoding="utf-8")
    return panda[: panda.index("[gripper]")]


def write_box_robot(folder: Path, name: str = "boxes") -> Path:
    """The Panda's arm with `BOX_GRIPPER`, named `name`, as `folder/NAME.toml`."""
    path = folder / f"{name}.toml"
    text = panda_arm().replace('name = "panda"', f'name = "{name}"') + BOX_GRIPPER
    path.write_text(text, encoding="utf-8")
    return path
