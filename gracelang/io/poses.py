"""Batched pose conversions between (position, quaternion) and 4×4 transforms (scipy)."""

from __future__ import annotations

import numpy as np

QUATERNION_TOLERANCE = 1e-6  # max | |q| − 1 | accepted; such quaternions are normalised


def transforms_from_quaternions(position: np.ndarray, quat_wxyz: np.ndarray) -> np.ndarray:
    """(N, 4, 4) from positions (N, 3) [m] and scalar-first unit quaternions (N, 4); check them
    first with `first_non_unit`."""
    from scipy.spatial.transform import Rotation  # 0.3 s to import: only when needed

    T = np.zeros((len(position), 4, 4))
    if len(position):
        T[:, :3, :3] = Rotation.from_quat(quat_wxyz, scalar_first=True).as_matrix()
    T[:, :3, 3] = position
    T[:, 3, 3] = 1.0
    return T


def first_non_unit(quat: np.ndarray) -> tuple[int, float] | None:
    """(index, norm) of the first quaternion whose norm is off 1 by more than the tolerance."""
    norm = np.linalg.norm(quat, axis=1)
    bad = np.flatnonzero(~(np.abs(norm - 1.0) <= QUATERNION_TOLERANCE))
    return (int(bad[0]), float(norm[bad[0]])) if len(bad) else None


def quaternions_from_transforms(T: np.ndarray) -> np.ndarray:
    """(N, 4) scalar-first unit quaternions (w ≥ 0) of the rotations of (N, 4, 4) transforms."""
    from scipy.spatial.transform import Rotation

    if not len(T):
        return np.zeros((0, 4))
    return Rotation.from_matrix(T[:, :3, :3]).as_quat(canonical=True, scalar_first=True)


def apply_frame(T_a_b: np.ndarray, T_b_grasp: np.ndarray) -> np.ndarray:
    """(N, 4, 4) T_a_grasp = T_a_b · T_b_grasp for one rigid (4, 4) T_a_b."""
    return np.einsum("ij,njk->nik", np.asarray(T_a_b, dtype=np.float64), T_b_grasp)


def inverse(T: np.ndarray) -> np.ndarray:
    """The inverse of one rigid (4, 4) transform."""
    T_inv = np.eye(4)
    T_inv[:3, :3] = T[:3, :3].T
    T_inv[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return T_inv
