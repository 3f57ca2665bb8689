"""`--robot NAME|FILE`: checked when the arguments are read, carried to the criteria's context;
execution is the Panda's only, so another robot's run optimizes and says it does not execute."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from cli_testkit import run, small_rules

from gracelang.cli.registry import EXIT_USAGE
from gracelang.runner import stages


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


def test_the_robot_reaches_the_context_and_the_run_does_not_execute(
    rules: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen = []
    perceive = stages.perceive_scene

    def spy(*args, **kwargs):
        perceived = perceive(*args, **kwargs)
        seen.append(perceived.context.robot)
        return perceived

    monkeypatch.setattr(stages, "perceive_scene", spy)
    folder = tmp_path / "run"
    code, _, err = run(rules, "--scene", "bowl", "--robot", "ur5e_2f85", "--out", str(folder))
    assert code == 0, err
    assert seen == ["ur5e_2f85"]
    assert "execution supports the Panda only for now" in err
    assert json.loads((folder / "report.json").read_text())["executed"] == []
