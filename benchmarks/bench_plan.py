"""How well `execution.plan` agrees with the executor's planner, and the logistic fitted to it.

For each scene (a built-in name or a generated `gen-shelf:SEED` / `gen-table:SEED`), the target
is perceived, `--samples` antipodal grasps are drawn and those whose pre-grasp `execution.reach`
solves are kept (up to `--grasps`); at each one's pre-grasp configuration (the one the
criterion judges) the executor's planner is asked for a path from home
(`joint_planner.plan`: the checked straight line, else RRT-Connect with 4,000 state checks,
then the executor's 5 mm re-check), in the simulated world. The criterion's path clearance
d_path and p > 0.5 are compared with "the planner found a path", on every kept grasp and on
those whose pre-grasp is free in the simulator (there the start and goal are not what decides).

`--fit` fits p = σ(C (d_path - c)) to the planner's answers on the scenes given (maximum
likelihood over a grid of c and C) and prints c and C: the criterion's defaults come from such a
fit on the tuning scenes; run the held-out scenes without it. `--rate` also times the criterion
(gradients, calls of 100, IK shared with execution.reach) on each scene's samples.

    python benchmarks/bench_plan.py --fit gen-shelf:0 gen-shelf:1 gen-table:0 gen-table:1 shelf
    python benchmarks/bench_plan.py gen-shelf:10 gen-shelf:11 gen-table:10 gen-table:11 diner
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang.criteria.execution.plan import PlanCriterion
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.sampling import AntipodalSampler


@dataclass(frozen=True)
class Case:
    scene: str
    d: float  # [m] the criterion's path clearance
    p: float  # the criterion's probability
    goal_free: bool  # the pre-grasp configuration is free in the simulator
    found: bool  # the planner found a path from home to it
    seconds: float  # the planner's time
    hit: str | None  # what the arm hits at the pre-grasp configuration, if anything

    @property
    def hand_hit(self) -> bool:
        """The pre-grasp collides with the hand or fingers alone: what collision.boxes judges,
        not the arm's links that this criterion measures."""
        if not self.hit or "(" not in self.hit:
            return False
        links = self.hit[self.hit.rindex("(") + 1 : -1].split(", ")
        return set(links) <= HAND_LINKS


HAND_LINKS = {"panda_hand", "panda_leftfinger", "panda_rightfinger"}


def rate(T: torch.Tensor, context) -> float:
    """Grasps per second of execution.plan's own logits and backward in calls of 100 over the
    grasps T (N, 4, 4), the IK shared with execution.reach: both together less reach alone."""
    reach, plan = ReachCriterion(), PlanCriterion()
    calls = list(T.split(100))

    def seconds(fn) -> float:
        start = time.perf_counter()
        for G in calls:
            G = G.clone().requires_grad_(True)
            fn(G).sum().backward()
        return time.perf_counter() - start

    seconds(lambda G: reach.logits(G, context) + plan.logits(G, context))  # warm
    both = seconds(lambda G: reach.logits(G, context) + plan.logits(G, context))
    alone = seconds(lambda G: reach.logits(G, context))
    return len(T) / (both - alone)


def cases(scene: str, samples: int, grasps: int, seed: int, speed: bool = False) -> list[Case]:
    """The kept grasps of one scene, each with the criterion's answer and the planner's."""
    from gracelang import sim
    from gracelang.runner.display import Display
    from gracelang.runner.stages import perceive_scene
    from gracelang.sim.armsearch import ArmSearch
    from gracelang.sim.execute import FINE_RESOLUTION
    from gracelang.sim.motion import joint_planner
    from gracelang.sim.motion.verify import line_hit

    world_scene = sim.load_scene(scene)
    with sim.build_world(world_scene, seed=seed) as world:
        context = perceive_scene(Display(quiet=True), world, world_scene.target, seed).context
        assert context.object is not None
        T = AntipodalSampler().sample(context.object, samples, seed)
        if speed:
            print(f"{scene}: {rate(T, context):.0f} grasps/s in calls of 100 ({len(T)} samples)")
        reach, plan = ReachCriterion(), PlanCriterion()
        with torch.no_grad():
            solved = reach.solve(T, context)
            kept = torch.nonzero(solved["pregrasp_distance"] < 1e-3)[:, 0][:grasps]
            T = T[kept]
            d = plan.distances(T, context)
            p = torch.sigmoid(plan.logits(T, context))
            q_pre = reach.solve(T, context)["pregrasp_q"].numpy()
        robot = world.robot
        assert robot is not None
        search = ArmSearch(world, world.objects[world_scene.target].body, None, "lift")
        out = []
        for k, q in enumerate(q_pre):
            goal_free = search.is_free(q)
            hit = None if goal_free else search.collision(allow_target=0.0)
            start = time.perf_counter()
            path = joint_planner.plan(
                robot.home, q, search.is_free, robot.lower, robot.upper, seed=seed * 1000 + k
            )
            found = path is not None and all(
                line_hit(a, b, search.is_free, robot.link_origins, FINE_RESOLUTION) is None
                for a, b in itertools.pairwise(path)
            )
            seconds = time.perf_counter() - start
            out.append(Case(scene, float(d[k]), float(p[k]), goal_free, found, seconds, hit))
        return out


def summary(label: str, rows: list[Case]) -> str:
    """Agreement of p > 0.5 with the planner, and the confusion counts."""
    if not rows:
        return f"{label}: no grasps"
    said = np.array([c.p > 0.5 for c in rows])
    found = np.array([c.found for c in rows])
    tp, tn = int((said & found).sum()), int((~said & ~found).sum())
    fp, fn = int((said & ~found).sum()), int((~said & found).sum())
    return (
        f"{label}: {len(rows)} grasps, planner found {int(found.sum())}; agreement "
        f"{(tp + tn) / len(rows):.2f} (p > 0.5 and found {tp}, p ≤ 0.5 and none {tn}, "
        f"p > 0.5 but none {fp}, p ≤ 0.5 but found {fn})"
    )


def fit(rows: list[Case], least: float = 0.0) -> tuple[float, float]:
    """(c [m], C [1/m]) maximising the likelihood of the planner's answers under
    σ(C (d - c)), on a grid (C at least `least`: a flatter logistic widens the horizon, which
    costs time)."""
    d = np.array([c.d for c in rows])
    y = np.array([c.found for c in rows], dtype=float)
    best = (-np.inf, 0.0, 0.0)
    for c in np.arange(-0.04, 0.0301, 0.001):
        for C in (20.0, 50.0, 100.0, 200.0, 300.0, 500.0, 1000.0):
            if least > C:
                continue
            z = C * (d - c)
            ll = float((y * -np.logaddexp(0, -z) + (1 - y) * -np.logaddexp(0, z)).sum())
            best = max(best, (ll, float(c), C))
    return best[1], best[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="+")
    parser.add_argument("--samples", type=int, default=300, help="antipodal grasps drawn")
    parser.add_argument("--grasps", type=int, default=30, help="kept per scene, at most")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--fit", action="store_true", help="fit the logistic to these scenes")
    parser.add_argument("--rate", action="store_true", help="also time it on each scene")
    parser.add_argument("--hits", action="store_true", help="list what the missed pre-grasps hit")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(machine())
    rows: list[Case] = []
    for scene in args.scenes:
        start = time.perf_counter()
        mine = cases(scene, args.samples, args.grasps, args.seed, args.rate)
        rows += mine
        planner = sum(c.seconds for c in mine)
        took = time.perf_counter() - start
        print(f"{summary(scene, mine)}  ({took:.0f} s, planner {planner:.0f} s)")
    print(summary("all", rows))
    print(summary("pre-grasp free in the simulator", [c for c in rows if c.goal_free]))
    arm = [c for c in rows if not c.hand_hit]
    print(summary("the hand clear at the pre-grasp (collision.boxes' part)", arm))
    if args.hits:
        for c in rows:
            if c.hit and c.p > 0.5:
                print(f"  {c.scene}: p {c.p:.2f} but the pre-grasp hits {c.hit}")
    if args.fit:
        for least in (0.0, 200.0):
            c, C = fit(arm, least)
            fitted = f"clearance {c * 1000:.0f} mm, sharpness {C:.0f} /m"
            print(f"fitted (sharpness ≥ {least:.0f}): {fitted}")


if __name__ == "__main__":
    main()
