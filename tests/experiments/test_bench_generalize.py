"""The generalize experiment end to end on one tuning scene with a tiny budget (slow)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from gracelang.experiments import Method, get_experiment, run_experiment
from gracelang.experiments.metrics import agreement, success
from gracelang.experiments.trial import OK

TINY = replace(
    get_experiment("generalize"),
    methods=(
        Method("GRaCE-50", "grace", "sec.grace", {"samples": 8, "steps": 1, "inner_steps": 1}),
        Method("filter-5000", "filter", "sec.grace", {"samples": 8}),
    ),
    top=2,
)


@pytest.mark.slow
def test_generalize_runs_on_a_tuning_scene_and_reports(tmp_path: Path) -> None:
    run = run_experiment(TINY, scenes=["gen-shelf:3-3"], out=tmp_path, progress=False)
    assert run.ran == 2 and run.failed == 0
    assert {(r.method, r.scene, r.seed, r.status) for r in run.rows} == {
        ("GRaCE-50", "gen-shelf:3", 0, OK),
        ("filter-5000", "gen-shelf:3", 0, OK),
    }
    table = run.files["table"].read_text()
    ag = agreement(r for r in run.rows if r.method == "GRaCE-50")
    assert "| all | 1 |" in table and "GRaCE-50 − filter-5000" in table
    assert str(success(r for r in run.rows if r.method == "GRaCE-50")) in table
    assert f"| GRaCE-50 | all | {ag.confident} | {ag.arm_failed} |" in table
    assert "gen-shelf:3" in table and "Why ranked grasps fail" in table
