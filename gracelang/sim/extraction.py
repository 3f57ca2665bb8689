"""How the hand takes a grasped object away: the motion's hand offsets, planned before closing.

`extract` (the default) lifts straight up as far as the space above allows, keeping CLEARANCE
below the first blocked probe, then retreats along the grasp's -z (back out the way the hand
came in, levelled where that points down), or towards the robot where that gets further, for
the rest of DISTANCE; `lift` is the fixed
straight lift of DISTANCE. The planner is plain numpy: `reach(offset, q_previous)` is the
simulator's only part, giving the arm's joint angles with the hand (and the carried object)
moved by `offset` [m, world frame], or None where the arm cannot go or something is in the way.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

ReachFn = Callable[[np.ndarray, np.ndarray], "np.ndarray | None"]

DISTANCE = 0.15  # [m] how far the object is taken
PROBE_STEP = 0.01  # [m] between two checked waypoints of `extract`
CLEARANCE = 0.01  # [m] `extract` stops this far short of the first blocked probe
LIFT_WAYPOINTS = 5  # `lift`: waypoints of the straight lift (IK alone, nothing checked)
EXTRACTIONS = ("extract", "lift")
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Extraction:
    """A planned motion: `lift` [m] up, then `retreat` [m] along the grasp's -z.

    `offsets` (N, 3) are the hand's waypoints relative to the grasp [m, world], `qs` the arm's
    joint angles there (N of them).
    """

    lift: float
    retreat: float
    offsets: np.ndarray
    qs: list[np.ndarray]

    @property
    def distance(self) -> float:
        """[m] along the path: lift + retreat."""
        return self.lift + self.retreat

    @property
    def displacement(self) -> float:
        """[m] from the grasp to the motion's end, straight."""
        return float(np.linalg.norm(self.offsets[-1])) if len(self.offsets) else 0.0

    def describe(self) -> str:
        """E.g. "lift 15.0 cm" or "lift 3.0 cm + retreat 12.0 cm"."""
        text = f"lift {self.lift * 100:.1f} cm"
        return text + (f" + retreat {self.retreat * 100:.1f} cm" if self.retreat > 0 else "")


def plan(
    mode: str,
    z_world_grasp: np.ndarray,
    q_grasp: np.ndarray,
    reach: ReachFn,
    toward_robot: np.ndarray | None = None,
) -> Extraction | None:
    """The motion for `mode` (one of EXTRACTIONS) from the grasp whose +z is `z_world_grasp`.

    `lift`: None if any waypoint is out of reach. `extract`: never None; check `distance`.
    The retreat goes back along the approach (levelled); where that is blocked short of the
    distance (a hand that came down into a shelf has no way back but up), it goes towards
    the robot instead (`toward_robot`, world, horizontal: the side a shelf is open to and the
    arm reaches best), whichever gets further.
    """
    if mode == "lift":
        heights = [UP * DISTANCE * s for s in np.linspace(0, 1, LIFT_WAYPOINTS + 1)[1:]]
        qs = _follow(heights, q_grasp, reach)
        if len(qs) < len(heights):
            return None
        return Extraction(DISTANCE, 0.0, np.array(heights), qs)
    if mode != "extract":
        raise ValueError(f"extraction must be one of {', '.join(EXTRACTIONS)}, not '{mode}'")
    up = _probe(np.zeros(3), UP, DISTANCE, q_grasp, reach)
    lift = len(up) * PROBE_STEP
    rest = round((DISTANCE - lift) / PROBE_STEP) * PROBE_STEP
    start = up[-1] if up else (np.zeros(3), q_grasp)
    back_path: list[tuple[np.ndarray, np.ndarray]] = []
    for way in (-np.asarray(z_world_grasp, dtype=float), toward_robot):
        direction = _level(way) if way is not None else None
        if direction is None or len(back_path) * PROBE_STEP >= rest - 1e-9:
            continue
        candidate = _probe(start[0], direction, rest, start[1], reach)
        if len(candidate) > len(back_path):
            back_path = candidate
    path = up + back_path
    offsets = np.array([o for o, _ in path]).reshape(-1, 3)
    return Extraction(lift, len(back_path) * PROBE_STEP, offsets, [q for _, q in path])


def _level(direction: np.ndarray) -> np.ndarray | None:
    """The unit retreat direction with its downward part removed (going down would drive the
    object into its support); None if nothing is left (the hand came straight up)."""
    level = direction.copy()
    level[2] = max(level[2], 0.0)
    norm = float(np.linalg.norm(level))
    return level / norm if norm > 1e-6 else None


def _probe(
    origin: np.ndarray, direction: np.ndarray, length: float, q_start: np.ndarray, reach: ReachFn
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Waypoints every PROBE_STEP along `direction` up to `length`; where one is blocked, those
    within CLEARANCE of it are dropped too."""
    n = round(length / PROBE_STEP)
    offsets = [origin + direction * (PROBE_STEP * k) for k in range(1, n + 1)]
    qs = _follow(offsets, q_start, reach)
    if len(qs) < n:
        qs = qs[: max(0, len(qs) - round(CLEARANCE / PROBE_STEP))]
    return list(zip(offsets, qs, strict=False))


def _follow(offsets: list[np.ndarray], q_start: np.ndarray, reach: ReachFn) -> list[np.ndarray]:
    """Joint angles for the offsets in order, each from the previous; stops at the first None."""
    qs: list[np.ndarray] = []
    for offset in offsets:
        q = reach(offset, qs[-1] if qs else q_start)
        if q is None:
            break
        qs.append(q)
    return qs
