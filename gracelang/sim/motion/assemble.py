"""A grasp trial's whole motion as one Trajectory: transit (home → pre-grasp, the planned
joint path), approach (the hand line to the grasp), close, extract (the hand lines of the
extraction, the gripper closed) and hold; each segment timed by gracelang.sim.motion.timing.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np

from gracelang.sim.motion.limits import JointLimits
from gracelang.sim.motion.timing import time_curve, time_line
from gracelang.sim.motion.trajectory import RATE, Segment, Trajectory

APPROACH_SPEED = 0.1  # [m/s] the open hand's speed on the way to the grasp
EXTRACT_SPEED = 0.2  # [m/s] the closed hand's speed while it takes the object away


class _Builder:
    def __init__(self, limits: JointLimits, rate: float):
        self.limits, self.rate = limits, rate
        self.times: list[np.ndarray] = []
        self.q: list[np.ndarray] = []
        self.qd: list[np.ndarray] = []
        self.segments: list[Segment] = []
        self.now = 0.0

    def add(self, name: str, gripper: str, pieces: list[tuple[np.ndarray, ...]]) -> None:
        start = self.now
        for times, q, qd in pieces:
            first = 0 if not self.times else 1  # the previous piece ended at this state
            self.times.append(self.now + times[first:])
            self.q.append(q[first:])
            self.qd.append(qd[first:])
            self.now += float(times[-1])
        self.segments.append(Segment(name, start, self.now, gripper))

    def still(self, name: str, gripper: str, q: np.ndarray, duration: float) -> None:
        times = np.append(np.arange(0.0, duration, 1.0 / self.rate), duration)
        n = len(times)
        self.add(name, gripper, [(times, np.tile(q, (n, 1)), np.zeros((n, len(q))))])

    def build(self) -> Trajectory:
        return Trajectory(
            self.limits.names,
            np.concatenate(self.times),
            np.concatenate(self.q),
            np.concatenate(self.qd),
            tuple(self.segments),
        )


def grasp_trajectory(
    limits: JointLimits,
    transit: Sequence[np.ndarray],
    approach: Sequence[np.ndarray],
    approach_distance: float,
    extraction: Sequence[np.ndarray],
    extraction_offsets: np.ndarray,
    close_time: float,
    hold_time: float,
    rate: float = RATE,
) -> Trajectory:
    """`transit`: joint waypoints home → pre-grasp with free straight lines between them;
    `approach`: pre-grasp → grasp (evenly spaced along the hand's `approach_distance` [m]);
    `extraction`: grasp → end, with the hand's offsets (N, 3) [m] from the grasp at each but
    the first; `close_time`, `hold_time` [s] with the arm still."""
    b = _Builder(limits, rate)
    b.add(
        "transit", "open", [time_line(p, q, limits, rate) for p, q in itertools.pairwise(transit)]
    )
    along = np.linspace(0.0, approach_distance, len(approach))
    b.add("approach", "open", [time_curve(np.stack(approach), limits, rate, along, APPROACH_SPEED)])
    b.still("close", "close", np.asarray(approach[-1]), close_time)
    if len(extraction) > 1:
        offsets = np.vstack([np.zeros(3), extraction_offsets])
        along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(offsets, axis=0), axis=1))])
        b.add(
            "extract",
            "close",
            [time_curve(np.stack(extraction), limits, rate, along, EXTRACT_SPEED)],
        )
    b.still("hold", "close", np.asarray(extraction[-1]), hold_time)
    return b.build()
