"""Wall time of the optimization stage alone: sampling plus GRaCE-OPT, for every rules file.

R = 50, T = 10, K = 2 (the paper's defaults, whatever the file's `optimize` block says; the
feasible pool at its default, `--param pool=0` for the paper's start from R draws) on the
target each file is meant for: the `use` files on the diner's spatula, every other file on the
shelf's mug (`--scene` puts them all on one scene). Perception runs once per scene, untimed.
Prints, per file, the median over seeds and where the time goes: sampling (the whole pool
when there is one), the criteria's forward pass and each criterion's share of it (they overlap,
since the hierarchy runs them on two threads; scoring the pool is part of it), and the rest
(backward passes and the optimizer); then U before (of the pool) and after.
The CPU column is the process's CPU time (both threads): on a shared machine it shows what the
run costs when the wall clock is inflated by other load. Target: at most 1.2 s
median wall time for every shipped file. The paper: ~14 s per grasp.

Run: python benchmarks/bench_optimize.py [--rules rules/sec.grace ...] [--scene shelf]
     [--repeats 3] [--param anneal=1 ...] [--robot ur5e_2f85]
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
PAPER = {"samples": 50, "steps": 10, "inner_steps": 2}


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


def scene_for(rules: Path) -> str:
    """The built-in scene a shipped file is meant for: tool use on the diner, else the shelf."""
    return "diner" if rules.stem.startswith("use") else "shelf"


def perceived(scene: str, cache: dict[str, tuple[str, gracelang.Context]], robot: str):  # type: ignore
    """The scene's target and its context for `robot` (perceived once per scene)."""
    if scene not in cache:
        with sim.build_world(scene, robot=robot) as world:
            target = world.scene.target
            cloud = sim.perceive(world, target=target)
            cache[scene] = (target, cloud.context(target, robot=robot))
    return cache[scene]


def measure(rules: Path, target: str, context, repeats: int, overrides: dict) -> float:  # type: ignore
    """Print one file's figures; return its median wall time [s]."""
    hierarchy = gracelang.compile_file(rules)
    spent = timed_backends(hierarchy)
    gracelang.optimize(hierarchy, context, seed=99, samples=8, steps=1)  # warm up (imports)
    spent.clear()
    walls, cpus, results = [], [], []
    for seed in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        results.append(gracelang.optimize(hierarchy, context, seed=seed, **overrides))
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    median, total = statistics.median(walls), sum(walls)
    sampling = sum(r.timings["sampling"] for r in results)
    pool = sum(r.timings.get("pool", 0.0) for r in results)  # scoring the pool, in "criteria"
    criteria = spent.pop("criteria")
    shares = ", ".join(f"{name} {seconds / total:.0%}" for name, seconds in spent.items())
    print(
        f"{rules.name:<22}{target:<9}{median:7.3f} s (CPU {statistics.median(cpus):5.2f} s)   "
        f"sampling {sampling / total:4.0%}, "
        f"criteria {criteria / total:4.0%} ({shares}; the pool's scoring {pool / total:.0%}), "
        f"backward + optimizer {(total - sampling - criteria) / total:4.0%}"
    )
    for r in results:
        print(
            f"{'':<31}U best {r.initial.utility.max():8.3f} -> {r.utility[0]:8.3f}, "
            f"mean {r.initial.utility.mean():8.3f} -> {r.utility.mean():8.3f}"
        )
    return median


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", action="append", help="a rules file (default: all shipped)")
    parser.add_argument("--scene", help="run every file on this scene (default: per file)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--param", action="append", default=[], help="optimizer override KEY=VALUE, e.g. anneal=1"
    )
    parser.add_argument("--robot", default="panda", help="a shipped robot or a description file")
    args = parser.parse_args()
    overrides = {**PAPER, **{k: float(v) for k, _, v in (p.partition("=") for p in args.param)}}
    files = (
        [Path(r) for r in args.rules] if args.rules else sorted((ROOT / "rules").glob("*.grace"))
    )
    print(f"machine: {machine()}")
    print(f"sampling + GRaCE-OPT, {overrides}, {args.robot}, median over {args.repeats} seeds:")
    print(f"{'rules':<22}{'target':<9}{'median':>9}   shares of the total time")
    cache: dict = {}
    medians = {}
    for rules in files:
        target, context = perceived(args.scene or scene_for(rules), cache, args.robot)
        medians[rules.name] = measure(rules, target, context, args.repeats, overrides)
    worst = max(medians, key=medians.get)  # type: ignore[arg-type]
    print(f"slowest: {worst} {medians[worst]:.3f} s (target 1.2 s)")


if __name__ == "__main__":
    main()
