"""A context names its robot; a path or a description given to it is kept as name or file."""

from __future__ import annotations

from pathlib import Path

import pytest

from gracelang.context import Context
from gracelang.robots import RobotError, resolve_robot
from gracelang.robots.shipped import path_of


def test_the_default_robot_is_the_panda() -> None:
    context = Context.from_arrays()
    assert context.robot == "panda"
    assert context.robot_description is resolve_robot("panda")


def test_a_shipped_file_or_description_is_kept_by_its_name() -> None:
    assert Context.from_arrays(robot=path_of("panda")).robot == "panda"
    assert Context(robot=resolve_robot("panda")).robot == "panda"  # type: ignore[arg-type]


def test_an_own_description_is_kept_by_its_path(tmp_path: Path) -> None:
    mine = tmp_path / "mine.toml"
    mine.write_text(path_of("panda").read_text().replace('"panda"', '"mine"', 1))
    context = Context.from_arrays(robot=mine)
    assert context.robot == str(mine.resolve())
    assert context.robot_description.name == "mine"


def test_an_unknown_robot_is_reported_when_its_description_is_asked_for() -> None:
    context = Context.from_arrays(robot="ur5")
    with pytest.raises(RobotError, match="unknown robot 'ur5'"):
        _ = context.robot_description
