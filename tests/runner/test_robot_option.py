"""`--robot NAME|FILE`: checked when the arguments are read, carried to the criteria's context
and to the simulated executor, which builds that robot; a gripper of boxes alone (no URDF) is
optimized for and not executed, which the run says."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from cli_testkit import run, small_rules

from gracelang.cli.common import executes
from gracelang.cli.registry import EXIT_USAGE
from gracelang.runner import stages
from tests.robots.box_gripper import write_box_robot


@pytest.fixture
def rules(tmp_path: Path) -> str:
    path = tmp_path / "clear_then_reach.grace"
    path.write_text(small_rules(samples=8))
    return str(path)


@pytest.mark.parametrize("command", ["run", "compare", "rank"])
def test_a_bad_description_is_a_usage_error_with_the_loader_s_message(
    rules: str, tmp_path: Path, command: str
) -> None:
    bad = tmp_path / "my_robot.toml"
    bad.write_text('name = "mine"\n')
    argv = {"run": [rules], "compare": ["compare", rules, rules], "rank": ["rank", rules, "g.npz"]}
    code, _, err = run(*argv[command], "--scene", "bowl", "--robot", str(bad))
    assert code == EXIT_USAGE
    assert f"argument --robot: {bad}" in err and "Traceback" not in err


def test_an_unknown_name_lists_the_shipped_robots(rules: str) -> None:
    code, _, err = run(rules, "--scene", "bowl", "--robot", "r2d2")
    assert code == EXIT_USAGE and "unknown robot 'r2d2'" in err and "ur5e_2f85" in err


def test_the_robot_reaches_the_context_and_the_executor(
    rules: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen = []
    perceive = stages.perceive_scene

    def spy(display, world, *args, **kwargs):
        perceived = perceive(display, world, *args, **kwargs)
        seen.append((perceived.context.robot, type(world.robot).__name__))
        return perceived

    monkeypatch.setattr(stages, "perceive_scene", spy)
    folder = tmp_path / "run"
    argv = ["--scene", "bowl", "--robot", "ur5e_2f85", "--top", "1", "--out", str(folder)]
    code, _, err = run(rules, *argv)
    assert code == 0, err
    assert seen == [("ur5e_2f85", "DescribedRobot")]
    assert "not executed" not in err
    executed = json.loads((folder / "report.json").read_text())["executed"]
    assert len(executed) == 1 and executed[0]["category"] != "sim_error"


def test_a_gripper_without_a_urdf_is_not_executed(tmp_path: Path) -> None:
    path = write_box_robot(tmp_path)
    err = io.StringIO()
    assert executes(str(path), True, err) is False
    assert "the gripper has no URDF for the simulator" in err.getvalue()
    assert executes("ur5e_2f85", True, io.StringIO()) is True
    assert executes(str(path), False, io.StringIO()) is False
