"""Simulation timings on this machine: perception, an arm trial, a floating-hand trial.

    python benchmarks/bench_sim.py [--repeats 5]

Prints medians over repeats (wall-clock seconds). Targets: perception (all cameras)
under 1 s, an arm trial under 2 s, a floating-hand trial under 0.2 s.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

from gracelang.sim import (
    FloatingHand,
    build_world,
    execute_grasp,
    perceive,
    reference_grasps,
)
from gracelang.sim.handgrasps import grasp_in_object

sys.path.insert(0, str(Path(__file__).parent))
from _machine import median_seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    n = args.repeats
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cpus, "
        f"{platform.system()} {platform.release()}, python {platform.python_version()}"
    )
    print(f"median of {n} repeats [s]")
    for name, target in (("diner", "spatula"), ("shelf", "mug"), ("box", "screwdriver")):
        start = time.perf_counter()
        world = build_world(name)
        built = time.perf_counter() - start
        grasp = reference_grasps(name, target, world.object_pose(target))[0]
        cameras = len(world.scene.cameras) or 4
        t_reset = median_seconds(world.reset, n)
        t_perceive = median_seconds(lambda w=world: perceive(w), n)
        t_context = median_seconds(lambda w=world, t=target: perceive(w).context(t), n)
        outcomes = []
        t_arm = median_seconds(
            lambda w=world, g=grasp, t=target, o=outcomes: o.append(execute_grasp(w, g, t)), n
        )
        ok = sum(o.success for o in outcomes)
        print(
            f"{name:>6}: build {built:.2f}  reset {t_reset:.3f}  perception ({cameras} cameras) "
            f"{t_perceive:.3f}  perception+context {t_context:.3f}  arm trial {t_arm:.3f} "
            f"({ok}/{len(outcomes)} succeeded)"
        )
        world.close()
    with FloatingHand("mug") as lab:
        grasp = grasp_in_object((0.045, 0, 0.0475), (-1, 0, 0), (0, 1, 0))
        outcomes = []
        t_hand = median_seconds(lambda: outcomes.append(lab.trial(grasp)), max(n, 10))
    print(
        f"floating hand (mug handle): {t_hand:.3f} per trial "
        f"({sum(o.success for o in outcomes)}/{len(outcomes)} held)"
    )


if __name__ == "__main__":
    main()
