"""Stand-in trial tasks for the executor tests (importable by spawned workers via sys.path)."""

from __future__ import annotations

import os
from pathlib import Path

from gracelang.experiments.grid import Method, TrialSpec
from gracelang.experiments.trial import GraspRecord, TrialRow, failed_row, worker_name

EYE = [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]]


def spec(target: str, seed: int = 0, label: str = "m") -> TrialSpec:
    method = Method(label, "filter", "sec.grace", {"samples": 4})
    return TrialSpec("fake", method, "sec.grace", (), "hash", "shelf", target, seed, 2)


def ok_row(s: TrialSpec, successes: int = 1) -> TrialRow:
    grasps = tuple(
        GraspRecord(
            i + 1,
            -1.0,
            {"clear": 0.9},
            1,
            True,
            i < successes,
            "success" if i < successes else "grasp_failure",
            "",
            0.1,
            EYE,
        )
        for i in range(s.top)
    )
    return TrialRow(
        s.key,
        s.experiment,
        s.method.label,
        s.method.optimizer,
        s.scene,
        s.target,
        s.seed,
        s.top,
        grasps=grasps,
        mean_probabilities={"clear": 0.9},
        initial_mean_probabilities={"clear": 0.5},
        timings={"optimize": 0.5, "trial": 0.1},
        worker=worker_name(),
    )


def task(s: TrialSpec, out: str | None) -> TrialRow:
    """`ok`: a row; `crash`: the worker dies; `raise`: an exception; `flaky`: raises once
    (remembered in a marker file under `out`); `bad`: a failed row as run_trial returns."""
    if s.target == "crash":
        os._exit(3)
    if s.target == "raise":
        raise RuntimeError("task broke")
    if s.target == "bad":
        return failed_row(s, "PyBullet went away")
    if s.target == "flaky":
        marker = Path(out or ".") / f"flaky-{s.seed}"
        if not marker.exists():
            marker.write_text("1")
            raise RuntimeError("first attempt fails")
    return ok_row(s)
