"""Grasps per second of `intention.region` in the optimizer's calls of 100 grasps.

    python benchmarks/bench_region.py [--scene shelf --scene diner] [--repeats 5] [--profile]

On the perceived target of each built-in scene (shelf mug, diner spatula; perception runs
once, untimed): sampler grasps and their ES-like children (σ = 1 cm, 0.1 rad), 2,000 of them in
calls of 100, forward only and forward + backward, with the rules' settings (handover, use).
Prints the median rate by wall clock and by process CPU time (the machine is shared: CPU time
is what the criterion costs when it has a core to itself). Target: 10,000 grasps/s
with gradients. Nothing here is asserted.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import sys
import time
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang import sim
from gracelang.context import Context
from gracelang.criteria.intention import RegionIntention
from gracelang.geometry import se3
from gracelang.sampling import AntipodalSampler

CALL = 100  # grasps per call, as GRaCE-OPT evaluates its population


def calls(context: Context, n: int = 2000, seed: int = 0) -> list[torch.Tensor]:
    T = AntipodalSampler().sample(context.object, n, seed=seed)
    gen = torch.Generator().manual_seed(seed + 1)
    sigma = torch.tensor([0.01] * 3 + [0.1] * 3, dtype=torch.float64)
    return list(
        se3.perturb(T, torch.randn(n, 6, generator=gen, dtype=torch.float64) * sigma).split(CALL)
    )


def rates(criterion: RegionIntention, context: Context, batches: list[torch.Tensor], grad: bool):
    """Median grasps/s over the calls: (wall clock, process CPU time)."""
    wall, cpu = [], []
    for T in batches:
        T = T.clone().requires_grad_(grad)
        w, c = time.perf_counter(), time.process_time()
        logits = criterion.logits(T, context)
        if grad:
            logits.sum().backward()
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    n = batches[0].shape[0]
    return n / statistics.median(wall), n / statistics.median(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scene", action="append", help="built-in scene (default shelf, diner)")
    parser.add_argument("--repeats", type=int, default=3, help="passes over the 20 calls")
    parser.add_argument("--profile", action="store_true", help="print where the time goes")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}")
    for scene in args.scene or ["shelf", "diner"]:
        with sim.build_world(scene) as world:
            target = world.scene.target
            context = sim.perceive(world, target=target).context(target)
        batches = calls(context) * args.repeats
        for task in ("handover", "use"):
            criterion = RegionIntention(task=task, radius=0.03)
            criterion.logits(batches[0], context)  # compiles or loads the kernel, groups parts
            fwd = rates(criterion, context, batches, grad=False)
            bwd = rates(criterion, context, batches, grad=True)
            print(
                f"intention.region {scene}/{target} ({len(context.object.points)} points) "
                f"task={task:8s} calls of {CALL}: forward {fwd[0]:7.0f} grasps/s "
                f"(CPU {fwd[1]:7.0f}), with gradients {bwd[0]:7.0f} (CPU {bwd[1]:7.0f})"
            )
        if args.profile:
            profiler = cProfile.Profile()
            profiler.runcall(rates, criterion, context, batches, True)
            pstats.Stats(profiler).sort_stats("tottime").print_stats(8)


if __name__ == "__main__":
    main()
