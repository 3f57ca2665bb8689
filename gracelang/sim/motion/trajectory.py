"""A timed joint trajectory: what a trial's arm does, sampled at RATE, in named segments.

Each segment starts and ends at rest; `at(t)` interpolates between samples (cubic Hermite on q
and q̇). `to_json` is gracelang's `trajectory.json` record, `joint_trajectory` the same motion
as a ROS 2 `trajectory_msgs/msg/JointTrajectory` message (docs/trajectories.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

FORMAT = "gracelang.trajectory"
VERSION = 1
RATE = 100.0  # [Hz] samples per second


@dataclass(frozen=True)
class Segment:
    """[start, end] [s] of a named part of the motion, and the gripper's command during it
    (`open` or `close`)."""

    name: str
    start: float
    end: float
    gripper: str = "open"


@dataclass(frozen=True)
class Trajectory:
    """joint_names (n,); times (T,) [s] from 0, increasing; q (T, n) [rad]; qd (T, n) [rad/s];
    segments in time order, covering [0, times[-1]]."""

    joint_names: tuple[str, ...]
    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    segments: tuple[Segment, ...]

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def segment(self, name: str) -> Segment:
        """The first segment called `name` (KeyError if none)."""
        for s in self.segments:
            if s.name == name:
                return s
        raise KeyError(name)

    def at(self, t: float) -> np.ndarray:
        """q (n,) at time t [s] (clamped to the trajectory), cubic Hermite between samples."""
        t = float(np.clip(t, 0.0, self.duration))
        k = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2))
        t0, t1 = self.times[k], self.times[k + 1]
        h = t1 - t0
        s = (t - t0) / h
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        return (
            h00 * self.q[k] + h10 * h * self.qd[k] + h01 * self.q[k + 1] + h11 * h * self.qd[k + 1]
        )

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(q, qd) at time t [s]: `at(t)`, and qd interpolated linearly between samples."""
        t = float(np.clip(t, 0.0, self.duration))
        qd = np.array([np.interp(t, self.times, self.qd[:, j]) for j in range(self.qd.shape[1])])
        return self.at(t), qd

    def to_json(self) -> dict[str, Any]:
        """The `trajectory.json` record (docs/trajectories.md)."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "joint_names": list(self.joint_names),
            "segments": [
                {
                    "name": s.name,
                    "start": round(s.start, 6),
                    "end": round(s.end, 6),
                    "gripper": s.gripper,
                }
                for s in self.segments
            ],
            "times": [round(float(t), 6) for t in self.times],
            "q": np.round(self.q, 7).tolist(),
            "qd": np.round(self.qd, 7).tolist(),
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Trajectory:
        if data.get("format") != FORMAT:
            raise ValueError(f"not a {FORMAT} record (format: {data.get('format')!r})")
        return cls(
            tuple(data["joint_names"]),
            np.asarray(data["times"], dtype=float),
            np.asarray(data["q"], dtype=float),
            np.asarray(data["qd"], dtype=float),
            tuple(Segment(**s) for s in data["segments"]),
        )

    def joint_trajectory(self) -> dict[str, Any]:
        """The motion as a ROS 2 trajectory_msgs/msg/JointTrajectory message (fields as in its
        .msg definition; `rosidl_runtime_py.set_message_fields` fills a message from it)."""
        points = []
        for t, q, qd in zip(self.times, self.q, self.qd, strict=True):
            sec = int(t)
            points.append(
                {
                    "positions": [round(float(x), 7) for x in q],
                    "velocities": [round(float(x), 7) for x in qd],
                    "time_from_start": {"sec": sec, "nanosec": round(float(t - sec) * 1e9)},
                }
            )
        return {"joint_names": list(self.joint_names), "points": points}
