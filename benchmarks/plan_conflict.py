"""Whether the arm can get to the grasps two hierarchies choose: `execution.plan` and the planner.

`gracec compare` shows p(path) only for a side whose rules have `execution.plan`. This runs the
same comparison (one world, one set of samples, seed `--seed`) and then, for the top grasps of
both sides, evaluates `execution.plan` (with `rules/plan.grace`'s parameters) at the pre-grasp
configuration `execution.reach` solves from a fresh context, the one the executor is handed
first, and asks the executor's planner for a path from home to that configuration
(`joint_planner.plan`: the checked straight line, else RRT-Connect, then the 5 mm re-check, as
`bench_plan.py`). On `conflict_plan` the sec.grace grasps whose configuration lies past the
column's band get p(path) near 0 and no path; the executor may still reach such a grasp with
another arm configuration (`sim/armsearch.py`), which `gracec compare --execute` shows.

    python benchmarks/plan_conflict.py conflict_plan
    python benchmarks/plan_conflict.py conflict_plan --rules rules/sec.grace rules/plan.grace
"""

from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

ROOT = Path(__file__).resolve().parents[1]
PLAN_RULES = ROOT / "rules/plan.grace"  # where `path` is declared


@dataclass(frozen=True)
class SidePaths:
    label: str  # "A" or "B"
    rules: str
    p_path: tuple[float, ...]  # execution.plan at each top grasp, best first
    found: tuple[bool, ...]  # the planner found a path to the same configuration
    q1: tuple[float, ...]  # [rad] that configuration's first joint
    reported: tuple[float, ...] | None  # the side's own p(path) (its optimizer's), if it has one

    def line(self) -> str:
        p = " ".join(f"{v:.2f}" for v in self.p_path)
        found = "".join("+" if f else "." for f in self.found)
        above = sum(v > 0.5 for v in self.p_path)
        own = ""
        if self.reported is not None:
            low, high = min(self.reported), max(self.reported)
            own = f"; as its optimizer reports them {low:.2f}-{high:.2f}"
        return (
            f"{self.label} {Path(self.rules).name}: p(path) {p}  ({above} of {len(self.p_path)} "
            f"above 0.5{own}; planner {found}, {sum(self.found)} found)"
        )


@dataclass(frozen=True)
class PathComparison:
    sides: tuple[SidePaths, ...]
    moved_mm: float  # median distance from each of A's top grasps to the nearest of B's
    moved_deg: float


def plan_conflict(
    scene: str, rules: tuple[Path, Path], seed: int = 0, top: int = 10
) -> PathComparison:
    """Compare `rules` on `scene` (no execution) and judge both sides' top grasps' paths."""
    from gracelang import sim
    from gracelang.compiler import compile_file
    from gracelang.criteria.execution.reach import ReachCriterion
    from gracelang.runner import CompareRequest, Display, run_compare
    from gracelang.runner.stages import perceive_scene
    from gracelang.sim.armsearch import ArmSearch
    from gracelang.sim.execute import FINE_RESOLUTION
    from gracelang.sim.motion import joint_planner
    from gracelang.sim.motion.verify import line_hit

    with tempfile.TemporaryDirectory() as tmp:
        request = CompareRequest(
            rules=rules,
            scene=scene,
            overrides={"seed": seed} if seed else {},
            top=top,
            execute=False,
            render=False,
            out=Path(tmp) / "compare",
        )
        comparison = run_compare(request, Display(quiet=True))
    assert comparison.moves is not None, comparison.no_grasp_reason
    plan = compile_file(PLAN_RULES)
    world_scene = sim.load_scene(scene)
    sides = []
    with sim.build_world(world_scene, seed=seed) as world:
        context = perceive_scene(Display(quiet=True), world, comparison.target, seed).context
        hierarchy = plan.specialize(context)
        k = hierarchy.spec.criterion_names.index("path")
        robot = world.robot
        assert robot is not None
        rng = np.random.default_rng(seed)  # drawn from by `choices` only; here: collision checks
        search = ArmSearch(world, world.objects[comparison.target].body, rng, "lift")
        for side in comparison.sides:
            T = side.result.grasps[: side.top(top)]
            with torch.no_grad():
                p = torch.sigmoid(hierarchy.logits(T, context)[:, k])
                q = ReachCriterion().solve(T, context)["pregrasp_q"].numpy()
            found = []
            for i, goal in enumerate(q):
                path = None
                if search.is_free(goal):
                    path = joint_planner.plan(
                        robot.home, goal, search.is_free, robot.lower, robot.upper,
                        seed=seed * 1000 + i,
                    )  # fmt: skip
                found.append(
                    path is not None
                    and all(
                        line_hit(a, b, search.is_free, robot.link_origins, FINE_RESOLUTION) is None
                        for a, b in itertools.pairwise(path)
                    )
                )
            own = side.result.probabilities.get("path")
            sides.append(
                SidePaths(
                    side.label,
                    str(side.report.rules),
                    tuple(float(v) for v in p),
                    tuple(found),
                    tuple(float(v) for v in q[:, 0]),
                    None if own is None else tuple(float(v) for v in own[: len(T)]),
                )
            )
    moves = comparison.moves
    return PathComparison(
        tuple(sides),
        float(np.median(moves.nearest_translation)) * 1000,
        float(np.degrees(np.median(moves.nearest_rotation))),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument(
        "--rules", nargs=2, default=["rules/sec.grace", "rules/plan.grace"], metavar="X.grace"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--top", type=int, default=10)
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(machine())
    rules = (Path(args.rules[0]), Path(args.rules[1]))
    result = plan_conflict(args.scene, rules, args.seed, args.top)
    print(f"{args.scene}, seed {args.seed}, top {args.top} of each side:")
    for side in result.sides:
        print("  " + side.line())
    moved = f"median {result.moved_mm:.0f} mm {result.moved_deg:.0f}°"
    print(f"  A's grasps to the nearest of B's: {moved}")


if __name__ == "__main__":
    main()
