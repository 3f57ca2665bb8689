"""The arm's joint limits for timing a motion: positions and velocities from the URDF,
accelerations from the manufacturer's documentation (a URDF has no acceleration limits).

The Panda's acceleration limits are the Franka Control Interface's documented joint limits
(q̈_max = 15, 7.5, 10, 12.5, 15, 20, 20 rad/s²). Trajectories use SCALE of both the velocity and
the acceleration limits, the margin a controller on a real arm keeps below its hard limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as pb

PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)  # [rad/s²]
SCALE = 0.5  # of the velocity and acceleration limits


@dataclass(frozen=True)
class JointLimits:
    """Per joint (n,): names, position bounds [rad], velocity [rad/s] and acceleration
    [rad/s²] limits, already scaled (SCALE) for timing."""

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


def arm_limits(
    body: int, joints: tuple[int, ...], client: int, acceleration=PANDA_ACCELERATION
) -> JointLimits:
    """The limits of `joints` of a loaded URDF `body`: names, bounds and velocities as the URDF
    gives them, with `acceleration` [rad/s²] (one per joint), both scaled by SCALE."""
    info = [pb.getJointInfo(body, j, physicsClientId=client) for j in joints]
    return JointLimits(
        names=tuple(i[1].decode() for i in info),
        lower=np.array([i[8] for i in info]),
        upper=np.array([i[9] for i in info]),
        velocity=SCALE * np.array([i[11] for i in info]),
        acceleration=SCALE * np.asarray(acceleration, dtype=float),
    )
