"""What a report shows, as small typed inputs, and their packing into the page's JSON.

The page gets everything it draws from this one JSON object: the cloud (downsampled, float32
positions and a label per point, base64), the hand's boxes in the grasp frame (from
`gracelang.geometry.gripper`, so the drawing is the one gripper model the criteria and the
executor use), and per grasp set the transforms, U, per-criterion probabilities, the level
satisfied, the first criterion that fails and the executed outcome.
"""

from __future__ import annotations

import base64
from collections.abc import Sequence
from dataclasses import dataclass, field
from itertools import cycle
from typing import Any

import numpy as np

from gracelang.errors import GraceError
from gracelang.geometry.gripper import DEFAULT, GripperModel

MAX_POINTS = 30_000  # points kept in a page: 30k * 12 B = 360 kB of positions before base64
MAX_GRASPS = 100  # grasps drawn per set, in the page and in a run's picture: the best ones
POINT_SIZE = 0.004  # [m] drawn size of a cloud point
LABEL_FLOOR = 300  # points every label keeps (if it has them) however small it is
VIEW_AZIMUTH, VIEW_ELEVATION = 0.6, 0.62  # [rad] the camera off `toward`, as in sim/render.py
PASS = 0.5  # a criterion or a level holds when its probability exceeds this (compiler's rule)
# Label colours away from the grasps' red-yellow-blue: vivid for the target's parts, muted for
# the rest of the scene (fixtures, other objects).
PART_COLORS = ("#7b3fa0", "#17a2b8", "#e377c2", "#8c564b", "#bcbd22", "#3b5bdb", "#ff7f0e")
CONTEXT_COLORS = ("#b4b4b4", "#c9bd9f", "#98a4b4", "#cdb7b7", "#a3b39a", "#8f8f8f")


def label_colors(is_target: Sequence[bool]) -> tuple[str, ...]:
    """A colour per label: the target's parts from PART_COLORS, the others CONTEXT_COLORS."""
    parts, others = cycle(PART_COLORS), cycle(CONTEXT_COLORS)
    return tuple(next(parts) if t else next(others) for t in is_target)


class ReportError(GraceError):
    """Inputs of a report that do not fit together (shapes, lengths, label indices)."""


@dataclass(frozen=True)
class SceneCloud:
    """Points of the scene with one legend label each (an object, or a part of the target)."""

    points_world: np.ndarray  # (N, 3) [m]
    labels: np.ndarray  # (N,) int, indexes `names`
    names: tuple[str, ...]  # legend entry per label, e.g. "mug: handle", "shelf"
    focus: tuple[bool, ...] = ()  # per label: the target's (kept densest, vivid); default all
    colors: tuple[str, ...] = ()  # "#rrggbb" per label; default from `focus`, `label_colors`

    def __post_init__(self) -> None:
        points = np.asarray(self.points_world, dtype=np.float64).reshape(-1, 3)
        labels = np.asarray(self.labels, dtype=np.int64).reshape(-1)
        if len(labels) != len(points):
            raise ReportError(f"cloud: {len(labels)} labels for {len(points)} points")
        if len(labels) and (labels.min() < 0 or labels.max() >= len(self.names)):
            raise ReportError(f"cloud labels must index the {len(self.names)} names")
        for name in ("focus", "colors"):
            if getattr(self, name) and len(getattr(self, name)) != len(self.names):
                raise ReportError(
                    f"cloud: {len(getattr(self, name))} {name} for {len(self.names)} names"
                )
        object.__setattr__(self, "points_world", points)
        object.__setattr__(self, "labels", labels)


@dataclass(frozen=True)
class Outcome:
    """What happened when a grasp was executed."""

    success: bool
    category: str  # e.g. "success", "drop", "collision", "robot_error"
    detail: str = ""
    firm: bool = False  # a success whose grip stayed firm (docs/scenes.md, Execution)
    grip: str = ""  # how the object sat in the hand, e.g. "turned 3°, slid 0.2 cm in the hand"


@dataclass(frozen=True)
class DrawnGrasps:
    """Grasps sorted best first, with what the hierarchy says of each (one side of a report)."""

    name: str
    T_world_grasp: np.ndarray  # (R, 4, 4)
    utility: np.ndarray  # (R,) U in [-2^N, -1]
    criteria: tuple[str, ...]  # (C,)
    level_of: tuple[int, ...]  # (C,) 0-based level of each criterion
    probabilities: np.ndarray  # (R, C)
    level_satisfied: np.ndarray  # (R,) levels that hold from the top, 0..N
    outcomes: dict[int, Outcome] = field(default_factory=dict)  # 0-based index -> outcome
    opening: float | None = None  # [m] the hand drawn open as it approaches; None: fully open
    hand: GripperModel = field(default=DEFAULT, compare=False)  # the robot's gripper, drawn

    def __post_init__(self) -> None:
        T = np.asarray(self.T_world_grasp, dtype=np.float64).reshape(-1, 4, 4)
        p = np.asarray(self.probabilities, dtype=np.float64)
        p = p.reshape(len(T), p.size // len(T) if len(T) else len(self.criteria))
        if p.shape[1] != len(self.criteria) or len(self.level_of) != len(self.criteria):
            raise ReportError(
                f"grasp set '{self.name}': {p.shape[1]} probability columns, "
                f"{len(self.level_of)} levels for {len(self.criteria)} criteria"
            )
        for name in ("utility", "level_satisfied"):
            if len(np.reshape(getattr(self, name), -1)) != len(T):
                raise ReportError(f"grasp set '{self.name}': {name} needs {len(T)} values")
        object.__setattr__(self, "T_world_grasp", T)
        object.__setattr__(self, "probabilities", p)

    @property
    def n_levels(self) -> int:
        return max(self.level_of, default=-1) + 1


def b64(array: np.ndarray) -> str:
    """Little-endian bytes of an array as base64 text (the page decodes it into a typed array)."""
    little = np.ascontiguousarray(array).astype(array.dtype.newbyteorder("<"), copy=False)
    return base64.b64encode(little.tobytes()).decode("ascii")


def downsample(
    labels: np.ndarray,
    max_points: int = MAX_POINTS,
    seed: int = 0,
    focus: np.ndarray | None = None,
    floor: int = LABEL_FLOOR,
) -> np.ndarray:
    """Sorted indices of at most `max_points` points: each label keeps a share proportional to
    its size but at least `floor` (or all it has), so that a small part stays visible; the
    labels in `focus` (bool per label) share half the budget as their floor."""
    labels = np.asarray(labels).reshape(-1)
    if len(labels) <= max_points:
        return np.arange(len(labels))
    kinds, counts = np.unique(labels, return_counts=True)
    floors = np.full(len(kinds), min(floor, max_points // len(kinds)))
    if focus is not None and np.asarray(focus)[kinds].any():
        chosen = np.asarray(focus)[kinds]
        floors[chosen] = max(floors[0], max_points // 2 // chosen.sum())
    floors = np.minimum(counts, floors)

    def quota(share: float) -> np.ndarray:
        return np.minimum(counts, np.maximum(floors, (share * counts).astype(np.int64)))

    low, high = 0.0, 1.0  # the largest share that fits the budget, by bisection
    for _ in range(40):
        mid = (low + high) / 2
        low, high = (mid, high) if quota(mid).sum() <= max_points else (low, mid)
    rng = np.random.default_rng(seed)
    keep = [
        rng.permutation(np.flatnonzero(labels == k))[:q]
        for k, q in zip(kinds, quota(low), strict=True)
    ]
    return np.sort(np.concatenate(keep))


def pack_cloud(cloud: SceneCloud, max_points: int = MAX_POINTS) -> dict[str, Any]:
    """The downsampled cloud: positions float32 (n*3) and labels uint16 as base64, a legend."""
    focus = np.array(cloud.focus or [True] * len(cloud.names), dtype=bool)
    keep = downsample(cloud.labels, max_points, focus=focus)
    labels = cloud.labels[keep]
    colors = cloud.colors or label_colors(focus.tolist())
    counts = np.bincount(labels, minlength=len(cloud.names))
    return {
        "count": len(keep),
        "point_size": POINT_SIZE,
        "total": len(cloud.labels),
        "positions": b64(cloud.points_world[keep].astype(np.float32)),
        "labels": b64(labels.astype(np.uint16)),
        "legend": [
            {"name": n, "color": c, "count": int(k)}
            for n, c, k in zip(cloud.names, colors, counts, strict=True)
        ],
    }


def first_failing(grasps: DrawnGrasps) -> np.ndarray:
    """(R,) index of the criterion that fails first, -1 where every level holds: in the first
    level that fails, its first criterion with p <= 0.5, else (only the product fails) the
    criterion of that level with the lowest p."""
    p = grasps.probabilities  # (R, C)
    level = np.asarray(grasps.level_satisfied, dtype=np.int64).reshape(-1, 1)  # (R, 1)
    in_level = np.asarray(grasps.level_of)[None, :] == level  # (R, C)
    failing = in_level & (p <= PASS)
    lowest = np.where(in_level, p, np.inf).argmin(axis=1)
    first = np.where(failing.any(axis=1), failing.argmax(axis=1), lowest)
    return np.where(in_level.any(axis=1), first, -1)


def pack_grasps(grasps: DrawnGrasps, max_grasps: int = MAX_GRASPS) -> dict[str, Any]:
    """One entry per drawn grasp (the best `max_grasps`): transform, U, p, level, fail, outcome."""
    n = min(len(grasps.T_world_grasp), max_grasps)
    fails = first_failing(grasps)[:n]
    utility = np.reshape(grasps.utility, -1)[:n]
    levels = np.reshape(grasps.level_satisfied, -1)[:n].astype(int)
    entries = [
        {
            "rank": i + 1,
            "T": np.round(grasps.T_world_grasp[i], 6).reshape(-1).tolist(),  # row-major 4x4
            "U": round(float(utility[i]), 6),
            "p": np.round(grasps.probabilities[i], 5).tolist(),
            "level": int(levels[i]),
            "fails": grasps.criteria[fails[i]] if fails[i] >= 0 else None,
            "outcome": _outcome_json(grasps.outcomes.get(i)),
        }
        for i in range(n)
    ]
    return {
        "name": grasps.name,
        "criteria": list(grasps.criteria),
        "levels": [
            [c for c, lv in zip(grasps.criteria, grasps.level_of, strict=True) if lv == k]
            for k in range(grasps.n_levels)
        ],
        "total": len(grasps.T_world_grasp),
        "executed": len(grasps.outcomes),
        "successes": sum(o.success for o in grasps.outcomes.values()),
        "firm": sum(o.firm for o in grasps.outcomes.values()),
        "hand": hand_json(grasps.hand, grasps.opening),
        "grasps": entries,
    }


def _outcome_json(outcome: Outcome | None) -> dict[str, Any] | None:
    if outcome is None:
        return None
    return {
        "success": outcome.success,
        "category": outcome.category,
        "detail": outcome.detail,
        "firm": outcome.firm,
        "grip": outcome.grip,
    }


def hand_json(hand: GripperModel = DEFAULT, opening: float | None = None) -> dict[str, Any]:
    """A gripper's boxes (palm, fingers) in the grasp frame at `opening` (fully open when None),
    and its TCP offset."""
    opening = hand.max_opening if opening is None else opening
    return {
        "opening": opening,
        "tcp": hand.tcp_offset,
        "boxes": [
            {"name": b.name, "center": b.center.tolist(), "half": b.half_extents.tolist()}
            for b in hand.hand_boxes(opening)
        ],
    }


def default_view(
    sets: Sequence[DrawnGrasps], cloud: SceneCloud, toward: np.ndarray | None = None
) -> dict[str, list[float]]:
    """Camera target (the TCPs of the best grasps, else the cloud's centre) and eye position,
    seen from `toward` (a world direction, e.g. to the robot) turned 35° about z and raised 35°
    (as the PNG's camera is), at a distance that frames the grasps."""
    tcp = np.concatenate(
        [(s.T_world_grasp[:10] @ np.array([0.0, 0.0, s.hand.tcp_offset, 1.0]))[:, :3] for s in sets]
        or [np.zeros((0, 3))]
    )
    anchor = tcp if len(tcp) else cloud.points_world  # (M, 3) [m]
    target = np.median(anchor, axis=0) if len(anchor) else np.zeros(3)
    spread = float(np.linalg.norm(anchor - target, axis=1).max()) if len(anchor) else 0.2
    flat = np.array([1.0, -1.0, 0.0]) if toward is None else np.asarray(toward, float).copy()
    flat[2] = 0.0
    flat = flat / (np.linalg.norm(flat) or 1.0)
    c, s = np.cos(VIEW_AZIMUTH), np.sin(VIEW_AZIMUTH)
    flat = np.array([c * flat[0] - s * flat[1], s * flat[0] + c * flat[1], 0.0])
    direction = np.cos(VIEW_ELEVATION) * flat + np.array([0.0, 0.0, np.sin(VIEW_ELEVATION)])
    eye = target + direction * max(0.7, 3.0 * spread)
    return {"target": target.round(5).tolist(), "eye": eye.round(5).tolist()}
