"""GRaCE-OPT's perturbation Σ: constant vs annealed, on every target of the sweep's scenes.

Each variant is a method of the `samples` experiment's kind (S; E and C, R = 50, T = 10, K = 2)
run as the sweep's own trials (`gracelang.experiments.run_trial`: perceive, optimize, execute
the best 10), serially, for every (scene, object, seed). Prints per run and variant the top-10
mean U, their spread (RMS distance of the grasp positions from their mean, a measure of how many
distinct grasps the ten are) and the successes; then totals. This is the measurement behind
`anneal = 0.2` (gracelang/optim/methods.py, docs/experiments.md).

Run: python benchmarks/bench_sigma.py [--seeds 0-5] [--variant NAME=KEY:VALUE,...]
e.g. --variant constant=anneal:1 --variant annealed=anneal:0.2 --variant 3mm=sigma_translation:0.003
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang.experiments import Experiment, Method, TrialRow, plan, run_trial

DEFAULT_VARIANTS = ("constant=anneal:1", "annealed=anneal:0.2")


def parse_variant(text: str) -> Method:
    """'name=key:value,key:value' → a GRaCE method with those parameters."""
    name, _, spec = text.partition("=")
    params = {}
    for item in filter(None, spec.split(",")):
        key, _, value = item.partition(":")
        params[key] = float(value)
    return Method(name, "grace", params={"samples": 50, **params})


def parse_seeds(text: str) -> list[int]:
    first, _, last = text.partition("-")
    return list(range(int(first), int(last or first) + 1))


def summary(row: TrialRow) -> str:
    utility = np.mean([g.utility for g in row.grasps])
    positions = np.array([np.asarray(g.T_world_grasp)[:3, 3] for g in row.grasps])
    spread = np.sqrt(((positions - positions.mean(0)) ** 2).sum(1).mean()) * 1000
    return f"U {utility:.3f} spread {spread:4.1f} mm {row.successes:2d}/{len(row.grasps)}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="0-5", help="a range, e.g. 0-5")
    parser.add_argument("--variant", action="append", help="NAME=KEY:VALUE,... (repeatable)")
    args = parser.parse_args()
    methods = tuple(parse_variant(v) for v in (args.variant or DEFAULT_VARIANTS))
    experiment = Experiment("sigma", "GRaCE-OPT: constant vs annealed Σ", methods)
    specs, _ = plan(experiment, seeds=parse_seeds(args.seeds))
    print(machine())
    runs: dict[tuple[str, str, int], dict[str, TrialRow]] = defaultdict(dict)
    for spec in specs:
        runs[(spec.scene, spec.target, spec.seed)][spec.method.label] = run_trial(spec)
    # the grid's order is method-major; print run by run, variants side by side
    totals: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for (scene, target, seed), rows in sorted(runs.items()):  # keys are unique
        line = f"{scene}/{target} seed {seed}:"
        for m in methods:
            row = rows[m.label]
            totals[m.label][0] += row.successes
            totals[m.label][1] += len(row.grasps)
            line += f"  {m.label} {summary(row)}"
        print(line, flush=True)
    for m in methods:
        ok, n = totals[m.label]
        print(f"{m.label}: {ok} of {n} executed grasps held ({dict(m.params)})")


if __name__ == "__main__":
    main()
