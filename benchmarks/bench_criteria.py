"""Grasps per second of the execution and collision criteria, each with gradients.

    python -m benchmarks.bench_criteria [--threads 1] [--repeats 5] [--profile] [--only boxes]

Prints, for this machine: `execution.reach` warm-started (pre-grasp included) on ES-like batches
(children next to their parents), `collision.robot` (the whole arm at the grasp and the
pre-grasp, in batches of 500 and in the optimizer's calls of 100), `execution.plan` (the arm
along its paths from the ready pose, in calls of 100), `collision.boxes` against a
20,000-point shelf cloud (in large batches, and in calls of 100), `collision.coal` (and
python-fcl) against a shelf of six boxes, and Ipopt vs damped least squares on the same IK
targets. Figures are medians of repeats; nothing here is asserted.
"""

from __future__ import annotations

import argparse
import cProfile
import os
import platform
import pstats
import statistics
import time
from collections.abc import Callable

import numpy as np
import torch

from gracelang.context import Box, Context, SceneGeometry
from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.criteria.collision.exact import ExactCollision
from gracelang.criteria.collision.robot import RobotCollision
from gracelang.criteria.execution import ik, ik_dls, ik_ipopt, kinematics
from gracelang.criteria.execution.plan import PlanCriterion
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import load_panda
from gracelang.geometry import se3
from gracelang.geometry.gripper import T_GRASP_PANDA_HAND

SHELF = [  # (centre, half extents) [m]: three boards, back wall, two sides; open towards -x
    ((0.7, 0.0, 0.2), (0.2, 0.5, 0.01)),
    ((0.7, 0.0, 0.6), (0.2, 0.5, 0.01)),
    ((0.7, 0.0, 1.0), (0.2, 0.5, 0.01)),
    ((0.9, 0.0, 0.6), (0.01, 0.5, 0.4)),
    ((0.7, -0.5, 0.6), (0.2, 0.01, 0.4)),
    ((0.7, 0.5, 0.6), (0.2, 0.01, 0.4)),
]


def shelf_cloud(n: int, seed: int = 0) -> np.ndarray:
    """n points on the shelf's box surfaces, proportional to area."""
    rng = np.random.default_rng(seed)
    halves = np.array([h for _, h in SHELF])
    area = halves[:, 0] * halves[:, 1] + halves[:, 1] * halves[:, 2] + halves[:, 0] * halves[:, 2]
    out = []
    for (c, h), k in zip(SHELF, rng.multinomial(n, area / area.sum()), strict=True):
        face = rng.integers(0, 6, k)
        u = rng.uniform(-1, 1, (k, 3))
        u[np.arange(k), face // 2] = np.where(face % 2, 1.0, -1.0)
        out.append(np.asarray(c) + u * np.asarray(h))
    return np.concatenate(out)


def shelf_boxes() -> SceneGeometry:
    boxes = []
    for c, h in SHELF:
        T = np.eye(4)
        T[:3, 3] = c
        boxes.append(Box(T, np.asarray(h)))
    return SceneGeometry(boxes=tuple(boxes))


def grasps_near_object(n: int, seed: int, center=(0.65, 0.0, 0.68)) -> torch.Tensor:
    """Grasps approaching an object on the middle board from the front, as a sampler would."""
    gen = torch.Generator().manual_seed(seed)
    T = torch.eye(4, dtype=torch.float64).repeat(n, 1, 1)
    T[:, :3, :3] = torch.tensor([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]])
    T[:, :3, 3] = torch.tensor(center) - torch.tensor([0.10, 0.0, 0.0])
    scale = torch.tensor([0.03] * 3 + [0.3] * 3, dtype=torch.float64)
    return se3.perturb(T, torch.randn(n, 6, generator=gen, dtype=torch.float64) * scale)


def children(parents: torch.Tensor, seed: int) -> torch.Tensor:
    """ES children: one perturbation per parent, σ = 5 mm and 0.03 rad in the tangent space."""
    gen = torch.Generator().manual_seed(seed)
    scale = torch.tensor([0.005] * 3 + [0.03] * 3, dtype=torch.float64)
    noise = torch.randn(parents.shape[0], 6, generator=gen, dtype=torch.float64) * scale
    return se3.perturb(parents, noise)


def rate(fn: Callable[[torch.Tensor], torch.Tensor], batches: list[torch.Tensor]) -> float:
    """Median grasps per second of logits + backward over the batches."""
    rates = []
    for T in batches:
        T = T.clone().requires_grad_(True)
        start = time.perf_counter()
        fn(T).sum().backward()
        rates.append(T.shape[0] / (time.perf_counter() - start))
    return statistics.median(rates)


def bench_reach(repeats: int, batch: int, profile: bool) -> None:
    panda = load_panda()
    gen = torch.Generator().manual_seed(0)
    q = panda.q_ready + 0.5 * (2 * torch.rand(batch, 7, generator=gen, dtype=torch.float64) - 1)
    q = torch.minimum(torch.maximum(q, panda.chain.lower), panda.chain.upper)
    parents = kinematics.fk(panda.chain, q) @ torch.from_numpy(np.linalg.inv(T_GRASP_PANDA_HAND))
    context = Context()
    criterion = ReachCriterion()
    start = time.perf_counter()
    p = torch.sigmoid(criterion.logits(parents, context))
    cold = batch / (time.perf_counter() - start)
    batches = [children(parents, seed) for seed in range(1, repeats + 1)]
    warm = rate(lambda T: criterion.logits(T, context), batches)
    print(
        f"execution.reach  cold (ready-pose seeds)        {cold:9.0f} grasps/s  "
        f"(B={batch}, p>0.5: {float((p > 0.5).double().mean()):.2f})"
    )
    print(f"execution.reach  warm, pre-grasp, gradients     {warm:9.0f} grasps/s  (target 5000)")
    if profile:
        _profile(lambda: criterion.logits(children(parents, 99), context).sum().backward())


def bench_robot(
    repeats: int, batch: int, profile: bool, free_arm: bool = True, robot: str = "panda"
) -> None:
    """collision.robot on ES-like children of grasps at the shelf's middle board, warm-started,
    with the IK solution shared with execution.reach: its own cost is the difference between
    the two criteria together and execution.reach alone; for `robot`'s arm and gripper."""
    context = Context(environment_points=shelf_cloud(20000), robot=robot)
    reach, robot = ReachCriterion(), RobotCollision(free_arm=free_arm)
    parents = grasps_near_object(batch, seed=0)
    p = torch.sigmoid(robot.logits(parents, context))  # warms the IK and free-arm stores
    batches = [children(parents, seed) for seed in range(1, repeats + 1)]
    both = rate(lambda T: reach.logits(T, context) + robot.logits(T, context), batches)
    alone = rate(lambda T: reach.logits(T, context), batches)
    own = 1 / (1 / both - 1 / alone)
    search = "with" if free_arm else "without"
    print(
        f"collision.robot  warm, pre-grasp, gradients     {own:9.0f} grasps/s  (target 10000; "
        f"{search} the free-arm search; B={batch}, "
        f"p>0.5: {float((p > 0.5).double().mean()):.2f}, IK shared with reach)"
    )
    print(f"execution.reach + collision.robot together     {both:9.0f} grasps/s")
    calls = [T for seed in range(repeats) for T in children(parents, 50 + seed).split(100)]
    both = rate(lambda T: reach.logits(T, context) + robot.logits(T, context), calls)
    alone = rate(lambda T: reach.logits(T, context), calls)
    print(f"collision.robot  the same in calls of 100 grasps  {1 / (1 / both - 1 / alone):9.0f} "
          "grasps/s  (optimizer)")  # fmt: skip
    if profile:
        T = children(parents, 99).requires_grad_(True)
        _profile(lambda: (reach.logits(T, context) + robot.logits(T, context)).sum().backward())


def bench_plan(repeats: int, batch: int, profile: bool) -> None:
    """execution.plan on the same children as `bench_robot`, in the optimizer's calls of 100,
    with the IK solution shared with execution.reach: its own cost is the difference."""
    context = Context(environment_points=shelf_cloud(20000), scene=shelf_boxes())
    reach, plan = ReachCriterion(), PlanCriterion()
    parents = grasps_near_object(batch, seed=0)
    p = torch.sigmoid(plan.logits(parents, context))  # warms the IK store, builds the grid
    calls = [T for seed in range(repeats) for T in children(parents, 50 + seed).split(100)]
    both = rate(lambda T: reach.logits(T, context) + plan.logits(T, context), calls)
    alone = rate(lambda T: reach.logits(T, context), calls)
    print(
        f"execution.plan   calls of 100, gradients        {1 / (1 / both - 1 / alone):9.0f} "
        f"grasps/s  (target 2000; shelf cloud and boxes, B={batch}, "
        f"p>0.5: {float((p > 0.5).double().mean()):.2f}, IK shared with reach)"
    )
    print(f"execution.reach + execution.plan together      {both:9.0f} grasps/s")
    if profile:
        T = children(parents, 99)[:100].requires_grad_(True)
        _profile(lambda: (reach.logits(T, context) + plan.logits(T, context)).sum().backward())


def bench_boxes(repeats: int, batch: int, profile: bool) -> None:
    context = Context(environment_points=shelf_cloud(20000))
    criterion = BoxesCollision()
    start = time.perf_counter()
    criterion.logits(grasps_near_object(10, 0), context)  # builds the cached sphere tree
    build = time.perf_counter() - start
    batches = [grasps_near_object(batch, seed) for seed in range(1, repeats + 1)]
    hit = float((criterion.logits(batches[0], context) < 0).double().mean())
    speed = rate(lambda T: criterion.logits(T, context), batches)
    print(
        f"collision.boxes  20,000-point shelf, gradients  {speed:9.0f} grasps/s  "
        f"(target 50000, B={batch}, in collision: {hit:.2f}; first call {1e3 * build:.0f} ms)"
    )
    calls = [T for seed in range(repeats) for T in grasps_near_object(2000, seed).split(100)]
    speed = rate(lambda T: criterion.logits(T, context), calls)
    print(f"collision.boxes  the same in calls of 100 grasps  {speed:9.0f} grasps/s  (optimizer)")
    if profile:
        _profile(lambda: criterion.logits(batches[0], context).sum().backward())


def bench_exact(repeats: int, batch: int, profile: bool) -> None:
    context = Context(scene=shelf_boxes())
    batches = [grasps_near_object(batch, seed) for seed in range(1, repeats + 1)]
    for engine in ("coal", "fcl"):
        criterion = ExactCollision(engine=engine)
        criterion.logits(batches[0][:10], context)
        speed = rate(lambda T, c=criterion: c.logits(T, context), batches)
        target = "(target 20000)" if engine == "coal" else "(alternative engine)"
        print(
            f"collision.coal   engine={engine:4s} shelf boxes, grads  {speed:9.0f} grasps/s  "
            f"{target}"
        )
    cloud = Context(environment_points=shelf_cloud(20000))
    criterion = ExactCollision(resolution=0.01)
    criterion.logits(batches[0][:10], cloud)  # builds the octree once
    speed = rate(lambda T: criterion.logits(T, cloud), batches)
    print(f"collision.coal   octree of the 20,000-point cloud     {speed:9.0f} grasps/s")
    if profile:
        criterion = ExactCollision()
        _profile(lambda: criterion.logits(batches[0], context).sum().backward())


def _ik_targets(n: int) -> torch.Tensor:
    """Reachable panda_hand targets (n, 4, 4): FK of configurations around the ready pose."""
    panda = load_panda()
    gen = torch.Generator().manual_seed(7)
    q = panda.q_ready + 0.8 * (2 * torch.rand(n, 7, generator=gen, dtype=torch.float64) - 1)
    return kinematics.fk(
        panda.chain, torch.minimum(torch.maximum(q, panda.chain.lower), panda.chain.upper)
    )


def bench_ik_solvers(n: int, n_batch: int) -> None:
    """Ipopt vs DLS, cold from the ready pose, on the same targets (and DLS on a full batch)."""
    panda = load_panda()
    few, many = _ik_targets(n), _ik_targets(n_batch)
    ready = panda.q_ready
    runs = [
        ("dls", few, lambda T: ik_dls.solve(panda.chain, T, ready.expand(len(T), -1))),
        ("dls+restarts", few, lambda T: ik.solve(panda, T, ready.expand(len(T), -1))),
        ("ipopt", few, lambda T: ik_ipopt.solve(panda.chain, T, ready.expand(len(T), -1))),
        ("dls+restarts", many, lambda T: ik.solve(panda, T, ready.expand(len(T), -1))),
    ]
    for name, targets, solve in runs:
        start = time.perf_counter()
        result = solve(targets)
        elapsed = time.perf_counter() - start
        d = se3.distance(kinematics.fk(panda.chain, result.q), targets)
        print(
            f"IK {name:12s} cold, {len(targets):5d} targets: {1e3 * elapsed / len(targets):8.3f} "
            f"ms/target, reached (d < 1e-5): {float((d < 1e-5).double().mean()):.3f}, "
            f"median d {float(d.median()):.1e}, max d {float(d.max()):.1e}"
        )


def _profile(fn: Callable[[], object]) -> None:
    profiler = cProfile.Profile()
    profiler.enable()
    fn()
    profiler.disable()
    pstats.Stats(profiler).sort_stats("tottime").print_stats(8)


BENCHES: dict[str, Callable[[argparse.Namespace], None]] = {
    "reach": lambda args: bench_reach(args.repeats, 2000, args.profile),
    "boxes": lambda args: bench_boxes(args.repeats, 10000, args.profile),
    "robot": lambda args: [
        bench_robot(args.repeats, 500, args.profile, f, args.robot) for f in (False, True)
    ],
    "plan": lambda args: bench_plan(args.repeats, 500, args.profile),
    "exact": lambda args: bench_exact(args.repeats, 5000, args.profile),
    "ik": lambda args: bench_ik_solvers(40, 2000),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--threads", type=int, default=1, help="torch intra-op threads")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--profile", action="store_true", help="print where the time goes")
    parser.add_argument("--only", choices=sorted(BENCHES), help="run one benchmark")
    parser.add_argument("--robot", default="panda", help="the robot of the `robot` benchmark")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    print(
        f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
        f"{platform.system()} {platform.release()}, python {platform.python_version()}, "
        f"torch {torch.__version__} ({torch.get_num_threads()} threads)"
    )
    for name, run in BENCHES.items():
        if args.only in (None, name):
            run(args)


if __name__ == "__main__":
    main()
