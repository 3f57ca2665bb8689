"""Timing a joint path within the joint velocity and acceleration limits, with TOPP-RA.

TOPP-RA (toppra) finds the fastest time law along a given geometric path under the limits, and
leaves the path itself as it was: the collision-checked path is the one the arm follows. A path
of straight joint-space pieces (a planned transit) is timed piece by piece, at rest at each
corner, so the timed motion stays on the checked lines; a path of dense IK waypoints along a
hand line (approach, extraction) is one cubic spline through them, with the hand's speed kept
under `hand_speed` by timing an extra coordinate, the hand's distance along the line.
"""

from __future__ import annotations

import logging

import numpy as np

from gracelang.sim.motion.limits import JointLimits

HAND_ACCELERATION = 1.0  # [m/s²] for the extra coordinate of a hand line
GRID = 100  # TOPP-RA grid points per piece


def warm() -> None:
    """Import toppra now (about 1 s: it loads scipy.interpolate and matplotlib), e.g. in a
    trial worker while the job is still optimizing."""
    import toppra  # noqa: F401


def time_line(
    a: np.ndarray, b: np.ndarray, limits: JointLimits, rate: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest along the straight joint line a→b: times (T,) [s] from 0, q (T, n),
    qd (T, n), sampled at `rate` [Hz] (and at the end)."""
    return _timed(np.stack([a, b]), limits, rate, None)


def time_curve(
    waypoints: np.ndarray,
    limits: JointLimits,
    rate: float,
    hand_distance: np.ndarray | None = None,
    hand_speed: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest along a cubic spline through `waypoints` (N, n); with `hand_distance` (N,)
    [m] (the hand's distance along its line at each waypoint) the hand stays below
    `hand_speed` [m/s]. Returns times, q, qd as `time_line` does."""
    extra = None
    if hand_distance is not None and hand_speed is not None:
        extra = (np.asarray(hand_distance, dtype=float), hand_speed)
    return _timed(np.asarray(waypoints, dtype=float), limits, rate, extra)


def _timed(waypoints, limits, rate, extra):
    import toppra
    import toppra.algorithm
    import toppra.constraint

    logging.getLogger("toppra").setLevel(logging.ERROR)
    points, velocity, acceleration = waypoints, limits.velocity, limits.acceleration
    if extra is not None:
        distance, speed = extra
        points = np.column_stack([waypoints, distance])
        velocity = np.append(velocity, speed)
        acceleration = np.append(acceleration, HAND_ACCELERATION)
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if steps.sum() < 1e-9:  # nothing to move
        n = waypoints.shape[1]
        return np.zeros(1), waypoints[:1].copy(), np.zeros((1, n))
    s = np.concatenate([[0.0], np.cumsum(np.maximum(steps, 1e-9))])
    s /= s[-1]
    path = toppra.SplineInterpolator(s, points) if len(points) > 2 else _Line(points)
    constraints = [
        toppra.constraint.JointVelocityConstraint(np.column_stack([-velocity, velocity])),
        toppra.constraint.JointAccelerationConstraint(
            np.column_stack([-acceleration, acceleration])
        ),
    ]
    grid = np.linspace(0.0, 1.0, GRID + 1)
    solver = toppra.algorithm.TOPPRA(
        constraints, path, gridpoints=grid, parametrizer="ParametrizeConstAccel"
    )
    law = solver.compute_trajectory(0.0, 0.0)
    if law is None:
        raise RuntimeError("TOPP-RA found no time law within the limits")
    duration = float(law.duration)
    times = np.append(np.arange(0.0, duration, 1.0 / rate), duration)
    if len(times) > 1 and times[-1] - times[-2] < 0.2 / rate:
        times = np.delete(times, -2)  # no sample closer than a fifth of a period to the end
    n = waypoints.shape[1]
    q, qd = law(times)[:, :n], law(times, 1)[:, :n]
    q[0], q[-1] = waypoints[0], waypoints[-1]
    qd[0], qd[-1] = 0.0, 0.0
    return times, q, qd


class _Line:
    """A straight path q(s) = a + s (b - a), s in [0, 1], in the interface toppra expects."""

    def __init__(self, points: np.ndarray):
        self.a, self.d = points[0], points[1] - points[0]
        self.dof = len(self.a)
        self.path_interval = np.array([0.0, 1.0])
        self.duration = 1.0

    def __call__(self, s, order: int = 0):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        if order == 0:
            return self.a + s[:, None] * self.d
        if order == 1:
            return np.tile(self.d, (len(s), 1))
        return np.zeros((len(s), self.dof))
