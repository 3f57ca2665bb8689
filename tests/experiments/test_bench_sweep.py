"""A tiny sweep end to end: simulated trials, resume, outputs; the same rows on Ray."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from gracelang.experiments import Experiment, Method, plan, run_experiment, run_trial
from gracelang.experiments.trial import FAILED, OK
from gracelang.sim import CATEGORIES

TINY = Experiment(
    "tiny",
    "A tiny sweep",
    (
        Method(
            "grace-tiny",
            "grace",
            "sec.grace",
            {"samples": 8, "steps": 1, "inner_steps": 1, "perturbations": 2},
        ),
        Method("filter-tiny", "filter", "sec.grace", {"samples": 8}),
    ),
    scenes=("shelf",),
    seeds=1,
    top=2,
)
WHERE = {"targets": ["mug"], "without": ["stable"]}  # stability is not available yet


def fingerprint(run) -> dict:
    """What a trial found and what happened to it, by key (timings and workers aside)."""
    return {
        r.key: [(g.T_world_grasp, g.utility, g.probabilities, g.category) for g in r.grasps]
        for r in run.rows
    }


@pytest.fixture(scope="module")
def serial(tmp_path_factory: pytest.TempPathFactory):
    out = tmp_path_factory.mktemp("tiny")
    seen: list[tuple[int, int]] = []
    run = run_experiment(TINY, out=out, progress=lambda d, t, row: seen.append((d, t)), **WHERE)
    return run, seen


def test_tiny_sweep_writes_rows_table_and_plots(serial) -> None:
    run, seen = serial
    assert seen == [(1, 2), (2, 2)] and run.ran == 2 and run.failed == 0
    for row in run.rows:
        assert row.status == OK and row.hierarchy == "reachable & clear & arm_clear"
        assert len(row.grasps) == 2 and all(g.category in CATEGORIES for g in row.grasps)
        assert row.grasps[0].utility >= row.grasps[1].utility
        assert set(row.mean_probabilities) == {"reachable", "clear", "arm_clear"}
        assert row.timings["optimize"] > 0 and row.timings["trial"] >= row.timings["optimize"]
    table = run.files["table"].read_text()
    assert "grace-tiny" in table and "filter-tiny" in table and "removed" in table
    assert run.files["successes"].stat().st_size > 5_000
    assert len(run.files["results"].read_text().splitlines()) == 2


def test_rerun_resumes_without_running_anything(serial) -> None:
    run, _ = serial
    again = run_experiment(TINY, out=run.folder, progress=False, **WHERE)
    assert again.ran == 0 and again.resumed == 2
    assert fingerprint(again) == fingerprint(run)


def test_a_broken_trial_is_a_failed_row_not_an_exception() -> None:
    specs, _ = plan(TINY, **WHERE)
    row = run_trial(replace(specs[0], target="no_such_object"))
    assert row.status == FAILED and "no_such_object" in (row.error or "")


def test_ray_local_gives_the_same_rows(serial, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    run, _ = serial
    on_ray = run_experiment(TINY, out=tmp_path, ray="local", workers=2, progress=False, **WHERE)
    assert on_ray.ran == 2 and fingerprint(on_ray) == fingerprint(run)


@pytest.mark.slow
def test_two_processes_give_the_same_rows(serial, tmp_path: Path) -> None:
    run, _ = serial
    parallel = run_experiment(TINY, out=tmp_path, workers=2, progress=False, **WHERE)
    assert parallel.ran == 2 and fingerprint(parallel) == fingerprint(run)
