"""Stability benchmark: accuracy and ROC AUC of both classifiers on held-out object kinds, and
their speed.

    python -m benchmarks.bench_stability                    # the shipped held-out set
    python -m benchmarks.bench_stability --data FOLDER      # a generated dataset's held-out split
    python -m benchmarks.bench_stability --robot ur5e_2f85  # the 2F-85's shipped held-out set

The held-out set (`gracelang/criteria/stability/weights/heldout.npz`) holds object kinds never
seen in training, labelled by the floating-hand trial; see docs/stability.md for how it and the
shipped weights were made. Each classifier is scored on the whole clouds (the training
clouds' kind: points all round the object) and, on all grasps, on the clouds seen from above
(`seen_from_above`: the points whose normals do not face down, as cameras above a table see
an object resting on it; refilled to the same count). Speed: the median of repeats for a
batch of grasps with 512 object points, without gradients (scoring) and with them
(optimisation steps).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch

from benchmarks._machine import machine, median_seconds
from gracelang.criteria.stability import AntipodalStability, NetStability
from gracelang.geometry.se3 import perturb
from gracelang.training.dataset import StabilityData, load_chunks, load_packed
from gracelang.training.metrics import accuracy, criterion_logits, roc_auc

HELDOUT = Path(__file__).resolve().parents[1] / "gracelang/criteria/stability/weights/heldout.npz"
ROBUST = {"shift": 0.01, "turn": math.radians(15)}  # the robust net: 1 cm, 15° (9 poses)


def classifiers(points: int = 512) -> list[tuple[str, object]]:
    """(label, criterion): the net, the robust net, the analytic classifier."""
    return [
        ("stability.net", NetStability(points=points)),
        ("net, 1 cm / 15°", NetStability(points=points, **ROBUST)),
        ("stability.antipodal", AntipodalStability(points=points)),
    ]


def heldout_of(robot: str) -> Path:
    """The shipped held-out set labelled by `robot`'s gripper (the Panda's: `HELDOUT`)."""
    from gracelang.criteria.stability.weights import SHIPPED, SHIPPED_GRIPPERS, weights_for
    from gracelang.robots import resolve_robot

    weights = weights_for(resolve_robot(robot))
    if weights == SHIPPED:
        return HELDOUT
    if weights.parent != SHIPPED_GRIPPERS:
        raise SystemExit(f"no shipped held-out set for {robot}'s gripper: pass --data FOLDER")
    return weights.with_name(f"{weights.stem}_heldout.npz")


UNSEEN_BELOW = -0.2  # n_z under which a point faces the support: the cameras above do not see it


def seen_from_above(data: StabilityData) -> StabilityData:
    """`data` with each cloud cut to the points whose normal's z (the object frame's up: the
    instances rest on z = 0) is at least UNSEEN_BELOW, repeated cyclically to the same count."""
    count = data.points.shape[1]
    keep = [np.flatnonzero(n[:, 2] >= UNSEEN_BELOW) for n in data.normals]
    rows = [k[np.arange(count) % len(k)] for k in keep]
    points = np.stack([p[r] for p, r in zip(data.points, rows, strict=True)])
    normals = np.stack([n[r] for n, r in zip(data.normals, rows, strict=True)])
    return replace(data, points=points, normals=normals)


def report_accuracy(data, robot: str = "panda") -> None:
    kinds = data.kinds[data.instance]
    print(
        f"held-out set: {len(data.labels)} grasps on {len(data.kinds)} objects "
        f"({', '.join(sorted(set(data.kinds)))}), {data.labels.mean():.1%} held"
    )
    print(f"{'classifier':<22}{'subset':<12}{'grasps':>7}{'held':>7}{'accuracy':>10}{'ROC AUC':>9}")
    for label, crit in classifiers():
        logits = criterion_logits(crit, data, robot)
        for subset in ("all", *sorted(set(data.kinds))):
            m = np.ones(len(kinds), bool) if subset == "all" else kinds == subset
            acc, auc = accuracy(logits[m], data.labels[m]), roc_auc(logits[m], data.labels[m])
            print(
                f"{label:<22}{subset:<12}{m.sum():>7}{data.labels[m].mean():>7.0%}"
                f"{acc:>10.3f}{auc:>9.3f}"
            )
        above = criterion_logits(crit, seen_from_above(data), robot)
        acc, auc = accuracy(above, data.labels), roc_auc(above, data.labels)
        print(
            f"{label:<22}{'from above':<12}{len(kinds):>7}{data.labels.mean():>7.0%}"
            f"{acc:>10.3f}{auc:>9.3f}"
        )


def grasps_for_speed(data, count: int) -> tuple[torch.Tensor, object]:
    """`count` grasps on the first held-out object: its grasps, perturbed copies to fill up."""
    g = data.grasps_of(0)
    base = torch.from_numpy(np.asarray(data.T_object_grasp[g], dtype=np.float64))
    gen = torch.Generator().manual_seed(0)
    delta = 0.01 * torch.randn(count, 6, generator=gen, dtype=torch.float64)
    return perturb(base[torch.arange(count) % len(base)], delta), data.context(0)


def report_speed(data, batch: int, repeats: int) -> None:
    T, ctx = grasps_for_speed(data, batch)
    print(f"speed, {batch} grasps, 512 object points, median of {repeats}:")
    for label, crit in classifiers(512):
        with torch.no_grad():
            t = median_seconds(lambda c=crit: c.logits(T, ctx), repeats, warmup=True)
        small = T[: batch // 10].clone().requires_grad_(True)
        tg = median_seconds(
            lambda c=crit, s=small: c.logits(s, ctx).sum().backward(), repeats, warmup=True
        )
        print(
            f"  {label:<22}{batch / t:>10.0f} grasps/s scoring, "
            f"{len(small) / tg:>8.0f} grasps/s with gradients"
        )


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--data", help="a generated dataset folder (default: the shipped held-out set)")
    p.add_argument(
        "--robot",
        default="panda",
        help="the robot whose gripper labelled the held-out set (default panda)",
    )
    p.add_argument("--batch", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args(argv)
    print(machine())
    data = load_chunks(args.data, "heldout") if args.data else load_packed(heldout_of(args.robot))
    report_accuracy(data, args.robot)
    report_speed(data, args.batch, args.repeats)


if __name__ == "__main__":
    main()
