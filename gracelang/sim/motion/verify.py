"""Checks of a Trajectory against what a controller needs: within the joint limits, continuous,
and collision-free when re-checked finer than it was planned.

The collision re-check walks the trajectory in time and halves a step until no tracked point of
the arm (`points(q)`: link frame origins, say) moves more than `resolution` [m] between two
checked states, so that every state a controller passes through is checked to that spacing.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gracelang.sim.motion.limits import JointLimits
from gracelang.sim.motion.trajectory import Trajectory

TOLERANCE = 0.02  # relative slack on the limits (TOPP-RA meets them at its grid points)


def limit_violations(
    trajectory: Trajectory, limits: JointLimits, tolerance: float = TOLERANCE
) -> list[str]:
    """What exceeds the position, velocity or acceleration limits (finite differences of q̇)."""
    out = []
    q, qd, t = trajectory.q, trajectory.qd, trajectory.times
    if (q < limits.lower - 1e-6).any() or (q > limits.upper + 1e-6).any():
        out.append("a position outside the joint bounds")
    ratio = np.abs(qd) / limits.velocity
    if ratio.max() > 1 + tolerance:
        out.append(f"velocity at {ratio.max():.3f} of the limit")
    acceleration = np.abs(np.diff(qd, axis=0)) / np.diff(t)[:, None]
    ratio = acceleration / limits.acceleration
    if ratio.max() > 1 + tolerance:
        out.append(f"acceleration at {ratio.max():.3f} of the limit")
    return out


def discontinuities(
    trajectory: Trajectory, limits: JointLimits, tolerance: float = TOLERANCE
) -> list[str]:
    """Jumps: times not increasing, a step between samples longer than the velocity limit
    allows, segments that leave gaps, and segments that do not start and end at rest."""
    out = []
    t, q = trajectory.times, trajectory.q
    dt = np.diff(t)
    if t[0] != 0.0 or (dt <= 0).any():
        out.append("times do not start at 0 and increase")
        return out
    step = np.abs(np.diff(q, axis=0)) / (dt[:, None] * limits.velocity)
    if step.max() > 1 + tolerance:
        out.append(f"a step of {step.max():.3f} times what the velocity limit allows")
    previous = 0.0
    for s in trajectory.segments:
        if abs(s.start - previous) > 1e-6:
            out.append(f"segment {s.name} starts at {s.start:.4f} s, not {previous:.4f} s")
        previous = s.end
        for edge in (s.start, s.end):
            k = int(np.argmin(np.abs(t - edge)))
            if abs(t[k] - edge) > 1e-6 or np.abs(trajectory.qd[k]).max() > 1e-6:
                out.append(f"segment {s.name} is not at rest at {edge:.4f} s")
    if abs(previous - trajectory.duration) > 1e-6:
        out.append("the segments do not end with the trajectory")
    return out


def first_collision(
    trajectory: Trajectory,
    is_free: Callable[[str, np.ndarray], bool],
    points: Callable[[np.ndarray], np.ndarray],
    resolution: float = 0.005,
) -> tuple[float, str] | None:
    """(time, segment) of the first state `is_free(segment name, q)` rejects, walking each
    segment so that `points(q)` (P, 3) [m] move at most `resolution` between checked states;
    None if every state is free."""
    for segment in trajectory.segments:
        t, q = segment.start, trajectory.at(segment.start)
        here = points(q)
        if not is_free(segment.name, q):
            return t, segment.name
        step = 1.0 / 100
        while t < segment.end - 1e-12:
            t_next = min(t + step, segment.end)
            q_next = trajectory.at(t_next)
            there = points(q_next)
            if np.linalg.norm(there - here, axis=1).max() > resolution and step > 1e-6:
                step /= 2
                continue
            if not is_free(segment.name, q_next):
                return t_next, segment.name
            t, here = t_next, there
            step *= 2
    return None


def line_hit(
    a: np.ndarray,
    b: np.ndarray,
    is_free: Callable[[np.ndarray], bool],
    points: Callable[[np.ndarray], np.ndarray],
    resolution: float = 0.005,
) -> np.ndarray | None:
    """The first state on the joint line a→b that `is_free` rejects, walking it so that
    `points(q)` move at most `resolution` [m] between checked states; None if all are free."""
    s, here, step = 0.0, points(a), 1.0 / 16
    while s < 1.0:
        s_next = min(s + step, 1.0)
        q = a + (b - a) * s_next
        there = points(q)
        if np.linalg.norm(there - here, axis=1).max() > resolution and step > 1e-5:
            step /= 2
            continue
        if not is_free(q):
            return q
        s, here = s_next, there
        step *= 2
    return None
