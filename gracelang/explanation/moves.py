"""How far two sets of grasps lie apart: the i-th with the i-th, and each with its nearest.

Rotations are measured modulo the hand's symmetry: a grasp and its twin turned by π about the
approach axis (+z) close the same fingers on the same points, so the angle between two grasps
is the smaller of the angles to the other and to its twin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_RZ_PI = np.diag([-1.0, -1.0, 1.0])  # rotation by π about the grasp's z axis


@dataclass(frozen=True)
class Moves:
    """Distances between the top grasps of A (k) and of B (m)."""

    translation: np.ndarray  # (min(k, m),) [m] between the i-th grasps
    rotation: np.ndarray  # (min(k, m),) [rad]
    nearest: np.ndarray  # (k,) index into B of each A grasp's nearest (by position)
    nearest_translation: np.ndarray  # (k,) [m]
    nearest_rotation: np.ndarray  # (k,) [rad]


def rotation_angles(R_a: np.ndarray, R_b: np.ndarray) -> np.ndarray:
    """(...,) [rad] angle between rotations (..., 3, 3), the hand's π-symmetry folded in."""
    angles = []
    for R in (R_b, R_b @ _RZ_PI):
        relative = np.einsum("...ji,...jk->...ik", R_a, R)  # R_a^T R
        cos = (np.trace(relative, axis1=-2, axis2=-1) - 1.0) / 2.0
        angles.append(np.arccos(np.clip(cos, -1.0, 1.0)))
    return np.minimum(*angles)


def grasp_moves(T_a: np.ndarray, T_b: np.ndarray) -> Moves:
    """Distances between grasps (k, 4, 4) and (m, 4, 4), world frame."""
    n = min(len(T_a), len(T_b))
    translation = np.linalg.norm(T_a[:n, :3, 3] - T_b[:n, :3, 3], axis=-1)
    rotation = rotation_angles(T_a[:n, :3, :3], T_b[:n, :3, :3])
    if len(T_a) == 0 or len(T_b) == 0:
        empty = np.zeros(0)
        return Moves(translation, rotation, empty.astype(int), empty, empty)
    gaps = np.linalg.norm(T_a[:, None, :3, 3] - T_b[None, :, :3, 3], axis=-1)  # (k, m)
    nearest = gaps.argmin(axis=1)
    return Moves(
        translation,
        rotation,
        nearest,
        gaps[np.arange(len(T_a)), nearest],
        rotation_angles(T_a[:, :3, :3], T_b[nearest, :3, :3]),
    )
