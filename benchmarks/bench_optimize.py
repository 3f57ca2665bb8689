"""Wall time of the optimization stage alone: sampling plus GRaCE-OPT on one shelf object.

R = 50, T = 10, K = 2 (the paper's defaults) with the S, E + C hierarchy (rules/sec.grace);
perception runs once, untimed. Prints the median over seeds, where the time goes (the criteria's
forward pass, and each criterion's share of it, which overlap since the hierarchy runs them on
two threads; the rest is backward passes and the optimizer), and U before and after.
Target (issue 5): under 1 s median. The paper: ~14 s per grasp, sample-and-filter 12 s.

Run: python benchmarks/bench_optimize.py [--rules rules/sec.grace] [--scene shelf] [--repeats 3]
     [--param anneal=1 ...]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

import gracelang
from gracelang import sim

ROOT = Path(__file__).parents[1]


def timed_backends(hierarchy: gracelang.Hierarchy) -> dict[str, float]:
    """Wrap each backend's `logits`, and the hierarchy's, to add their forward times [s] into
    the returned dict (the hierarchy's under "criteria": they overlap on two threads)."""
    spent: dict[str, float] = defaultdict(float)
    all_logits = hierarchy.logits

    def timed_all(T, context):  # type: ignore[no-untyped-def]
        start = time.perf_counter()
        out = all_logits(T, context)
        spent["criteria"] += time.perf_counter() - start
        return out

    hierarchy.logits = timed_all  # type: ignore[method-assign]
    for name, backend in hierarchy.backends().items():
        forward = backend.logits

        def timed(T, context, _forward=forward, _name=name):  # type: ignore[no-untyped-def]
            start = time.perf_counter()
            out = _forward(T, context)
            spent[_name] += time.perf_counter() - start
            return out

        backend.logits = timed  # type: ignore[method-assign]
    return spent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", default=str(ROOT / "rules/sec.grace"))
    parser.add_argument("--scene", default="shelf")
    parser.add_argument("--object", default=None)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--param", action="append", default=[], help="optimizer override KEY=VALUE, e.g. anneal=1"
    )
    args = parser.parse_args()
    overrides = {k: float(v) for k, _, v in (p.partition("=") for p in args.param)}
    print(f"machine: {machine()}")
    hierarchy = gracelang.compile_file(args.rules)
    with sim.build_world(args.scene) as world:
        target = args.object or world.scene.target
        context = sim.perceive(world, target=target).context(target)
    print(
        f"{hierarchy} on {args.scene}/{target}: {len(context.object.points)} object points, "
        f"{len(context.environment_points)} environment points"
    )
    spent = timed_backends(hierarchy)
    gracelang.optimize(hierarchy, context, seed=99, samples=8, steps=1)  # warm up (imports)
    spent.clear()
    walls, results = [], []
    for seed in range(args.repeats):
        start = time.perf_counter()
        results.append(gracelang.optimize(hierarchy, context, seed=seed, **overrides))
        walls.append(time.perf_counter() - start)
    median = statistics.median(walls)
    last = results[-1]
    print(
        f"sampling + GRaCE-OPT (R={last.params['samples']}, T={last.params['steps']}, "
        f"K={last.params['inner_steps']}, Θ={last.params['perturbations']}): median "
        f"{median:.3f} s over {args.repeats} seeds; {last.evaluations} grasp evaluations"
    )
    total = sum(walls)
    sampling = sum(r.timings["sampling"] for r in results)
    print(f"  sampling            {sampling / total:6.1%}")
    criteria = spent.pop("criteria")
    print(f"  criteria forward    {criteria / total:6.1%}, of which, overlapping on two threads:")
    for name, seconds in spent.items():
        print(f"    {name:<18}{seconds / total:6.1%}")
    rest = total - sampling - criteria
    print(f"  backward + optimizer {rest / total:6.1%}")
    for r in results:
        print(
            f"  seed: U best {r.initial.utility.max():.3f} -> {r.utility[0]:.3f}, "
            f"mean {r.initial.utility.mean():.3f} -> {r.utility.mean():.3f}"
        )


if __name__ == "__main__":
    main()
