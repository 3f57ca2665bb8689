"""Functional grasps (the paper's Fig. 8): on which part do GRaCE's best grasps lie?

    python -m benchmarks.bench_functional [--png-dir docs/img] [--top 5] [--seed 0] [--case NAME]

For each case (scene, object, task) it perceives the object, optimizes with the rules file of the
task (default: the no-stability variants `rules/use_holds.grace`, `rules/handover_holds.grace`),
measures with `grasped_part` which part lies between the finger pads of each of the `top` best
grasps, executes the best grasp with the simulated Panda and writes a picture of the ten best
grasps coloured by utility. It prints one line per case: the fraction of the top grasps on the
part the task prefers (and on the part it falls back to), the best grasp's part and satisfied
level, whether it lifted, and the wall time. Torch runs on one thread: on a shared, loaded
2-core machine two threads make the batched IK of `execution.reach` many times slower.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

import gracelang
from gracelang import sim
from gracelang.criteria.intention import grasped_part
from gracelang.runner import stages
from gracelang.runner.display import Display
from gracelang.scenes.model import CameraSpec
from gracelang.sim.render import render_world_png, view_camera

RULES = Path(__file__).resolve().parent.parent / "rules"


@dataclass(frozen=True)
class Case:
    """One demonstration: grasp `target` in `scene` for `task`; `expect` is where it should lie."""

    scene: str
    target: str
    task: str
    expect: str  # the part the top grasps should hold
    why: str

    @property
    def name(self) -> str:
        return f"{self.scene}_{self.target}_{self.task}"


CASES = (
    Case("diner", "spatula", "use", "handle", "use: by the handle"),
    Case("diner", "pan", "use", "handle", "use: by the handle"),
    Case("diner", "pan", "handover", "body", "handover: the body, the handle free"),
    Case("diner", "fork_2", "handover", "head", "handover: the head, free"),
    Case("diner", "fork_1", "handover", "head", "handover: the head, bowl_1 beside it"),
    Case("diner_free", "fork", "handover", "head", "handover: the head, free"),
    Case("diner_free", "scissors", "handover", "blade", "handover: the blades, free"),
    Case("diner_blocked", "fork", "handover", "handle", "head hemmed in: falls back to handle"),
    Case("diner_blocked", "scissors", "handover", "handle", "blades hemmed in: falls back"),
)


@dataclass(frozen=True)
class CaseResult:
    case: Case
    parts: list[str | None]  # part held by each of the top grasps
    levels: list[int]  # satisfied level of each of the top grasps
    success: bool | None  # the best grasp executed (None: not executed)
    category: str
    seconds: float

    def fraction(self, part: str) -> float:
        return sum(p == part for p in self.parts) / max(1, len(self.parts))


def utility_range(n_levels: int) -> tuple[float, float]:
    """Colour scale of the pictures: U = -1 (every rule holds, blue) down to -2^(N-1) (red).

    U = Σ 2^(N-i) P_i - 2^N, so a grasp that satisfies all but the last rule sits near -2
    (light), one that satisfies only the first near -2^(N-1) (red). A fixed scale makes the
    pictures comparable: blue is functional, pale is feasible but not functional.
    """
    return (-(2.0 ** (n_levels - 1)), -1.0)


def close_camera(world: sim.World, target: str) -> CameraSpec:
    """Like the scene pictures' camera (over the robot's shoulder), closer and steeper."""
    return view_camera(world, target, elevation=0.9, distance=0.42)


def run_case(
    case: Case,
    rules: Path | None = None,
    top: int = 5,
    seed: int = 0,
    png: Path | None = None,
    execute: bool = True,
    **overrides: Any,
) -> CaseResult:
    """Perceive, optimize (seeded), measure the parts, execute the best grasp, render."""
    start = time.perf_counter()
    rules = rules or RULES / f"{case.task}_holds.grace"
    hierarchy = gracelang.compile_file(rules)
    display = Display(quiet=True)
    report = stages.new_report(rules, hierarchy, case.scene, case.target, seed, None, overrides)
    with sim.build_world(case.scene, seed=seed) as world:
        context = stages.perceive_scene(display, world, case.target, seed, case.task).context
        result = stages.optimize_grasps(
            display, report, hierarchy, context, None, {**overrides, "seed": seed}
        )
        assert context.object is not None  # perception always gives the target's cloud
        parts = grasped_part(result.grasps[:top], context.object)
        levels = [int(v) for v in result.level_satisfied[:top]]
        outcome = None
        if execute:
            stages.execute_grasps(display, report, world, result, [0], seed, case.target)
            outcome = report.executed[0]
        if png is not None:
            best = result.grasps[:10].numpy()
            render_world_png(
                world,
                png,
                best,
                np.asarray(result.utility[:10]),
                close_camera(world, case.target),
                title=f"{case.scene} / {case.target} / {case.task}: "
                f"{sum(p == case.expect for p in parts)} of {len(parts)} best on the {case.expect}",
                score_range=utility_range(len(hierarchy.levels)),
            )
    return CaseResult(
        case,
        parts,
        levels,
        outcome.success if outcome else None,
        outcome.category if outcome else "not executed",
        time.perf_counter() - start,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--png-dir", type=Path, default=None, help="write functional_CASE.png")
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--case", action="append", help="run only these cases (by name)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    from benchmarks._machine import machine

    print(f"functional grasps, top {args.top}, seed {args.seed}; {machine()}")
    for case in CASES:
        if args.case and case.name not in args.case:
            continue
        png = args.png_dir / f"functional_{case.name}.png" if args.png_dir else None
        r = run_case(case, top=args.top, seed=args.seed, png=png)
        print(
            f"{case.name:34s} expect {case.expect:6s}: {r.fraction(case.expect):4.0%} of top "
            f"{args.top} (parts {','.join(str(p) for p in r.parts)}; levels "
            f"{','.join(map(str, r.levels))}); best executed: {r.category}; {r.seconds:5.1f} s"
        )


if __name__ == "__main__":
    main()
