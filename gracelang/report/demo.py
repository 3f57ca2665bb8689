"""A synthetic report with no simulator: a mug on a table beside a box, grasps round the mug.

Used by the tests and `benchmarks/bench_report.py` (any size of cloud and grasp set), and to
preview the page: `python -m gracelang.report.demo out.html [POINTS] [GRASPS] [--compare]`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from gracelang.geometry.gripper import TCP_OFFSET
from gracelang.report.data import DrawnGrasps, Outcome, SceneCloud
from gracelang.report.page import write_report_html

CRITERIA = ("stable", "reachable", "clear", "handover")
LEVEL_OF = (0, 1, 1, 2)
NAMES = ("table", "box", "mug: body", "mug: handle")
MUG_CENTRE = np.array([0.0, 0.0, 0.05])  # [m] world frame, mug axis along z
MUG_RADIUS = 0.04  # [m]


def demo_cloud(n_points: int = 200_000, seed: int = 0) -> SceneCloud:
    """`n_points` points: table top (60 %), box (20 %), mug body (17 %) and handle (3 %)."""
    rng = np.random.default_rng(seed)
    n = (np.array([0.6, 0.2, 0.17, 0.03]) * n_points).astype(int)
    n[0] += n_points - n.sum()
    table = np.c_[rng.uniform(-0.4, 0.4, (n[0], 2)), np.zeros(n[0])]
    lo, hi = np.array([0.15, -0.05, 0.0]), np.array([0.25, 0.05, 0.12])  # [m] box corners
    box = rng.uniform(lo, hi, (n[1], 3))
    axis, side = rng.integers(0, 3, n[1]), rng.integers(0, 2, n[1])
    box[np.arange(n[1]), axis] = np.where(side == 1, hi[axis], lo[axis])  # onto a face
    angle = rng.uniform(0, 2 * np.pi, n[2])
    body = np.c_[MUG_RADIUS * np.cos(angle), MUG_RADIUS * np.sin(angle), rng.uniform(0, 0.1, n[2])]
    arc = rng.uniform(-np.pi / 2, np.pi / 2, n[3])
    handle = np.c_[-MUG_RADIUS - 0.025 * np.cos(arc), np.zeros(n[3]), 0.05 + 0.03 * np.sin(arc)]
    handle += rng.normal(0, 0.003, handle.shape)
    points = np.concatenate([table, box, body, handle])
    labels = np.repeat(np.arange(4), n)
    return SceneCloud(points, labels, NAMES, (False, False, True, True))


def demo_grasps(n_grasps: int = 50, seed: int = 0, name: str = "grace") -> DrawnGrasps:
    """Side grasps round the mug, approach towards its axis, with made-up probabilities; U and
    the levels follow the GRaCE definitions, so the set is sorted and consistent."""
    rng = np.random.default_rng(seed)
    azimuth = rng.uniform(0, 2 * np.pi, n_grasps)
    height = rng.uniform(0.04, 0.09, n_grasps)
    approach = np.c_[-np.cos(azimuth), -np.sin(azimuth), np.zeros(n_grasps)]  # (R, 3) +z
    closing = np.c_[-np.sin(azimuth), np.cos(azimuth), np.zeros(n_grasps)]  # (R, 3) +x
    T = np.tile(np.eye(4), (n_grasps, 1, 1))
    T[:, :3, 0], T[:, :3, 2] = closing, approach
    T[:, :3, 1] = np.cross(approach, closing)
    tcp = MUG_CENTRE[None] + np.c_[np.zeros((n_grasps, 2)), height - MUG_CENTRE[2]]
    T[:, :3, 3] = tcp - TCP_OFFSET * approach
    p = 1 / (1 + np.exp(-rng.normal(2.0, 2.5, (n_grasps, len(CRITERIA)))))
    levels = np.stack([p[:, np.array(LEVEL_OF) == k].prod(axis=1) for k in range(3)], 1)
    utility = levels @ np.array([4.0, 2.0, 1.0]) - 8.0
    satisfied = np.cumprod(levels > 0.5, axis=1).sum(axis=1)
    order = np.argsort(-utility)
    outcomes = {
        i: Outcome(
            bool(satisfied[order[i]] >= 2), "success" if satisfied[order[i]] >= 2 else "drop"
        )
        for i in range(min(5, n_grasps))
    }
    return DrawnGrasps(
        name, T[order], utility[order], CRITERIA, LEVEL_OF, p[order], satisfied[order], outcomes
    )


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__.splitlines()[-1].strip(), file=sys.stderr)
        return 2
    points = int(argv[1]) if len(argv) > 1 and argv[1].isdigit() else 200_000
    grasps = int(argv[2]) if len(argv) > 2 and argv[2].isdigit() else 50
    sets = [demo_grasps(grasps, 0, "grace")]
    if "--compare" in argv:
        sets.append(demo_grasps(grasps, 1, "filter"))
    meta = {"scene": "synthetic mug", "points": points, "grasps": grasps}
    path = write_report_html(Path(argv[0]), demo_cloud(points), sets, "demo report", meta)
    print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
