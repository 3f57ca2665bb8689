"""A run where nothing is feasible says so before executing; `--min-level` refuses to execute;
the picture and the page draw at most the best MAX_GRASPS grasps, grasps.npz keeps them all."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_testkit import run, small_rules

from gracelang import sim
from gracelang.cli.registry import EXIT_REFUSED, EXIT_USAGE
from gracelang.report import MAX_GRASPS
from gracelang.report.page import read_payload

ROOT = Path(__file__).parents[2]


@pytest.fixture
def rules(tmp_path: Path) -> str:
    path = tmp_path / "clear_then_reach.grace"
    path.write_text(small_rules(samples=8))
    return str(path)


@pytest.fixture
def out_of_reach(tmp_path: Path) -> str:
    """The bowl scene with the robot's base 3 m back: every grasp is clear, none is reachable."""
    text = (ROOT / "gracelang/scenes/data/bowl.toml").read_text()
    path = tmp_path / "far_bowl.toml"
    path.write_text(text.replace("position = [0, 0, 0]", "position = [-3, 0, 0]", 1))
    return str(path)


def test_min_level_refuses_to_execute_where_no_grasp_reaches_it(
    rules: str, out_of_reach: str, tmp_path: Path
) -> None:
    folder = tmp_path / "run"
    code, out, err = run(rules, "--scene", out_of_reach, "--min-level", "2", "--out", str(folder))
    assert code == EXIT_REFUSED, err
    said = err.index(
        "not every level holds: no grasp reaches level 2 (reach): `reach` (best p < 0.01) blocks"
    )
    assert "executing" not in err[said:]  # said before, and nothing was executed
    report = json.loads((folder / "report.json").read_text())
    assert report["summary"]["outcome"] == "refused" and report["executed"] == []
    assert "level 2" in report["refusal"] and report["infeasible"].startswith("no grasp reaches")
    assert "refused: no grasp reaches level 2" in out


def test_the_default_gate_still_executes_level_one_grasps(
    rules: str, out_of_reach: str, tmp_path: Path
) -> None:
    code, _, err = run(rules, "--scene", out_of_reach, "--top", "1", "--out", str(tmp_path / "r"))
    assert code == 0, err
    assert "not every level holds: no grasp reaches level 2" in err
    report = json.loads((tmp_path / "r/report.json").read_text())
    assert report["summary"]["executed"] == 1 and not report["executed"][0]["success"]


def test_min_level_outside_the_rules_levels_is_a_usage_error(rules: str) -> None:
    code, _, err = run(rules, "--scene", "bowl", "--min-level", "3")
    assert code == EXIT_USAGE and "levels 1 to 2" in err


def test_pictures_draw_the_best_grasps_and_the_file_keeps_all(
    rules: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    drawn: list[int] = []
    render = sim.render_scene_png

    def counting(world, path, grasps, scores, target=None):
        drawn.append(len(grasps))
        return render(world, path, grasps[:1], scores[:1], target=target)

    monkeypatch.setattr(sim, "render_scene_png", counting)
    folder = tmp_path / "run"
    argv = ["--method", "filter", "--samples", str(MAX_GRASPS + 60), "--no-execute"]
    code, _, err = run(rules, "--scene", "bowl", *argv, "--out", str(folder))
    assert code == 0, err
    kept = len(np.load(folder / "grasps.npz")["transforms"])
    assert kept > MAX_GRASPS
    assert drawn == [MAX_GRASPS]
    page = read_payload((folder / "report.html").read_text())
    assert len(page["sets"][0]["grasps"]) == MAX_GRASPS
