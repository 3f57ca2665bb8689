"""Parallel speedup of a benchmark sweep: the same small sweep on 1 and N workers (and Ray).

Runs a small grid (GRaCE with few samples and filter-100 on shelf's targets, a few seeds, the top
4 executed) into fresh folders, once per executor, and prints each wall time, the speedup over
one worker and whether every trial gave the same result (grasps, probabilities, outcomes).
`--without stable` removes stability for shorter trials (the executors do not care).

Run: python benchmarks/bench_experiments.py [--workers 2] [--seeds 2] [--ray] [--without stable]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang.experiments import Experiment, Method, run_experiment

SMALL = Experiment(
    "small",
    "A small sweep for executor timings",
    (
        Method("GRaCE-10", "grace", "sec.grace", {"samples": 10, "steps": 2}),
        Method("filter-100", "filter", "sec.grace", {"samples": 100}),
    ),
    scenes=("shelf",),
    top=4,
)


def fingerprint(run) -> dict:  # type: ignore[no-untyped-def]
    return {
        r.key: [(g.T_world_grasp, g.utility, g.probabilities, g.category) for g in r.grasps]
        for r in run.rows
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--ray", action="store_true", help="also run on a local Ray instance")
    parser.add_argument("--without", nargs="*", default=[])
    args = parser.parse_args()
    print(f"machine: {machine()}")
    runs = {}
    configs = [("1 worker", {"workers": 1}), (f"{args.workers} workers", {"workers": args.workers})]
    if args.ray:
        configs.append(
            (f"ray local ({args.workers} CPUs)", {"ray": "local", "workers": args.workers})
        )
    with tempfile.TemporaryDirectory() as tmp:
        for name, where in configs:
            run = run_experiment(
                SMALL, seeds=args.seeds, without=args.without, out=Path(tmp) / name,
                progress=False, **where,
            )  # fmt: skip
            runs[name] = run
            print(
                f"{name:>24}: {run.ran} trials in {run.seconds:6.1f} s wall "
                f"(trials summed {run.trial_seconds:6.1f} s, {run.failed} failed)"
            )
    base = runs["1 worker"]
    for name, run in runs.items():
        if run is base:
            continue
        same = fingerprint(run) == fingerprint(base)
        print(
            f"{name}: speedup over 1 worker {base.seconds / run.seconds:.2f}x; "
            f"per-trial results identical: {same}"
        )


if __name__ == "__main__":
    main()
