"""Whether PyBullet and MuJoCo judge the same floating-hand grasps alike.

    python benchmarks/bench_engines.py                 # 10 training objects, 10 grasps each
    python benchmarks/bench_engines.py --objects 20 --grasps 40 --seed 1 --list
    python benchmarks/bench_engines.py --robot ur5e_2f85      # the Robotiq 2F-85's linkage

The grasps are the stability dataset's: the training objects `0..N-1` of `--seed` (as
`python -m gracelang.training.generate` draws them: the instance, its cloud and its grasps,
half antipodal and half perturbed), each judged in both engines' floating hand
(gracelang.sim.engines; the Panda's, or `--robot`'s gripper). Prints per engine the
successes, the firm successes (turned < 15°, slid < 1 cm in the grip: gracelang.sim.grip),
the finger contacts' sink at the closing force and the time per trial; then how often the
two agree on held and on firm, and each disagreement's cause: the approach (a collision in
one engine only), held (dropped in one), or firm (which measurement is past its threshold in
which engine). `--list` prints every disagreeing grasp with both outcomes.
"""

from __future__ import annotations

import argparse
import math
import time
from collections import Counter
from dataclasses import dataclass

import numpy as np

from gracelang.geometry.gripper import gripper_model
from gracelang.robots import DEFAULT_ROBOT
from gracelang.scenes.objects import PartedObject
from gracelang.sim.engines import ENGINES, disagreement, floating_lab
from gracelang.sim.outcome import TrialOutcome
from gracelang.training.grasps import sample_grasps
from gracelang.training.label import ChunkSpec
from gracelang.training.objects import random_instance, surface_cloud

CLOUD_POINTS = 2048  # as the dataset's chunks


@dataclass(frozen=True)
class Judged:
    """One grasp's outcome in each engine (ENGINES order) and its finger sink there [m]."""

    kind: str
    index: int
    outcomes: tuple[TrialOutcome, ...]
    sinks: tuple[float | None, ...]  # None: the hand never closed


def grasps_of(
    seed: int, index: int, count: int, robot: str = DEFAULT_ROBOT
) -> tuple[str, PartedObject, np.ndarray]:
    """(kind, object, grasps (count, 4, 4)) of the dataset's training chunk `index`, drawn
    for `robot`'s gripper."""
    spec = ChunkSpec(seed, "train", index, count, CLOUD_POINTS)
    rng = spec.rng()
    kind = spec.kinds[index % len(spec.kinds)]
    obj = random_instance(kind, rng).build()
    points, normals = surface_cloud(obj, CLOUD_POINTS, rng)
    T_object_grasp, _ = sample_grasps(points, normals, count, rng, gripper_model(robot))
    return kind, obj, T_object_grasp


def judge(
    seed: int, objects: int, grasps: int, robot: str = DEFAULT_ROBOT
) -> tuple[list[Judged], dict[str, float]]:
    """Every grasp judged in every engine, and each engine's trial time [s] in all."""
    judged, seconds = [], dict.fromkeys(ENGINES, 0.0)
    for index in range(objects):
        kind, obj, T_object_grasp = grasps_of(seed, index, grasps, robot)
        labs = [floating_lab(engine, obj, robot) for engine in ENGINES]
        try:
            for k, T in enumerate(T_object_grasp):
                outcomes, sinks = [], []
                for engine, lab in zip(ENGINES, labs, strict=True):
                    start = time.perf_counter()
                    outcome = lab.trial(T)
                    seconds[engine] += time.perf_counter() - start
                    outcomes.append(outcome)
                    sinks.append(lab.last_sink if outcome.grip is not None else None)
                judged.append(Judged(kind, k, tuple(outcomes), tuple(sinks)))
        finally:
            for lab in labs:
                lab.close()
    return judged, seconds


def cause(j: Judged) -> str | None:
    """Why the engines disagree on this grasp (None: they agree on held and on firm)."""
    return disagreement(j.outcomes)


def describe(o: TrialOutcome) -> str:
    if o.grip is None:
        return o.detail
    g = o.grip
    firm = "firm" if o.firm else ", ".join(g.failures()) or "not held"
    return f"{o.detail}; {math.degrees(g.rotation):.1f}°, {g.slip * 100:.2f} cm ({firm})"


def report(judged: list[Judged], seconds: dict[str, float], listing: bool) -> None:
    n = len(judged)
    print(f"{n} grasps\n\n| engine | held | firm | finger sink (median, max) | ms/trial |")
    print("|---|---|---|---|---|")
    for e, engine in enumerate(ENGINES):
        held = sum(j.outcomes[e].success for j in judged)
        firm = sum(j.outcomes[e].firm for j in judged)
        sinks = [s for j in judged if (s := j.sinks[e]) is not None and s > 0]
        sink = f"{np.median(sinks) * 1000:.2f} mm, {max(sinks) * 1000:.2f} mm" if sinks else "–"
        print(
            f"| {engine} | {held} ({held / n:.0%}) | {firm} ({firm / n:.0%}) | {sink} "
            f"| {seconds[engine] / n * 1000:.0f} |"
        )
    same_held = sum(j.outcomes[0].success == j.outcomes[1].success for j in judged)
    same_firm = sum(j.outcomes[0].firm == j.outcomes[1].firm for j in judged)
    print(f"\nagree on held: {same_held}/{n} ({same_held / n:.0%})")
    print(f"agree on firm: {same_firm}/{n} ({same_firm / n:.0%})")
    causes = Counter(c for j in judged if (c := cause(j)) is not None)
    print("\n| disagreement | grasps |\n|---|---|")
    for text, count in causes.most_common():
        print(f"| {text} | {count} |")
    if listing:
        for j in judged:
            if cause(j) is not None:
                print(f"\n{j.kind} #{j.index}: {cause(j)}")
                for engine, o in zip(ENGINES, j.outcomes, strict=True):
                    print(f"  {engine}: {describe(o)}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=10, help="training objects 0..N-1")
    parser.add_argument("--grasps", type=int, default=10, help="grasps per object")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--robot", default=DEFAULT_ROBOT, help="whose gripper (default: Panda)")
    parser.add_argument("--list", action="store_true", help="print every disagreeing grasp")
    args = parser.parse_args()
    start = time.perf_counter()
    judged, seconds = judge(args.seed, args.objects, args.grasps, args.robot)
    report(judged, seconds, args.list)
    print(f"\n{time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
