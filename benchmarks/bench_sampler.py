"""Time of the antipodal sampler q0 on the perceived clouds of the built-in scenes' targets.

The sampler draws GRaCE-OPT's pool (100 grasps by default) and all of sample-and-filter's
grasps (5,000 for filter-5000), so its cost per grasp sets what a larger pool costs. Prints,
per scene and target, the median over seeds of drawing 100 and 1,000 grasps, on one torch
thread (as in a benchmark worker). Nothing here is asserted.

Run: python benchmarks/bench_sampler.py [--scenes shelf diner] [--repeats 3]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang import sim
from gracelang.sampling import AntipodalSampler

COUNTS = (100, 1000)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", nargs="+", default=["shelf", "diner"])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}")
    print(f"{'scene':<10}{'target':<12}{'points':>7}" + "".join(f"{n:>10} grasps" for n in COUNTS))
    sampler = AntipodalSampler()
    for scene in args.scenes:
        with sim.build_world(scene) as world:
            clouds = {
                t: sim.perceive(world, target=t).context(t).object for t in world.scene.targets
            }
        for target, cloud in clouds.items():
            sampler.sample(cloud, 16, seed=99)  # compiles the kernels on a fresh install
            cells = []
            for n in COUNTS:
                times = []
                for seed in range(args.repeats):
                    start = time.perf_counter()
                    sampler.sample(cloud, n, seed)
                    times.append(time.perf_counter() - start)
                cells.append(f"{statistics.median(times):11.3f} s    ")
            print(f"{scene:<10}{target:<12}{len(cloud.points):>7}" + "".join(cells))


if __name__ == "__main__":
    main()
