"""Synthetic part-labelled clouds and a tiny SE(3) exponential for the intention tests."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.context import Context
from gracelang.geometry.gripper import FINGER_LENGTH, FINGER_MOUNT

HALF_LENGTH = 0.10  # [m] each half of the stick
THICKNESS = 0.015  # [m] square cross-section
REGION_Z = FINGER_MOUNT + FINGER_LENGTH / 2  # [m] middle of the contact box along +z
# [m] lift of a top-down grasp centred on the stick that brings the box bottom to the stick top
BOX_TO_STICK = THICKNESS / 2 + FINGER_LENGTH / 2


def stick_cloud(n: int = 600, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A stick along world y: handle (label 0) for y < 0, blade (label 1) for y > 0."""
    rng = np.random.default_rng(seed)
    points = np.column_stack(
        [
            rng.uniform(-THICKNESS / 2, THICKNESS / 2, n),
            rng.uniform(-HALF_LENGTH, HALF_LENGTH, n),
            rng.uniform(-THICKNESS / 2, THICKNESS / 2, n),
        ]
    )  # (n, 3) [m]
    labels = (points[:, 1] > 0).astype(np.int64)  # (n,)
    return points, labels


def stick_context(kind: str = "knife", task: str | None = None, seed: int = 0) -> Context:
    points, labels = stick_cloud(seed=seed)
    return Context.from_arrays(
        points, part_labels=labels, part_names=("handle", "blade"), object_kind=kind, task=task
    )


def top_down_grasps(y: np.ndarray, height: float = 0.0, yaw: float = 0.0) -> torch.Tensor:
    """Grasps (B, 4, 4) approaching straight down, closing across the stick (world x), centred
    at world y, with the contact box centre `height` [m] above the stick's axis."""
    y = np.atleast_1d(np.asarray(y, dtype=np.float64))
    c, s = np.cos(yaw), np.sin(yaw)
    # grasp +z = world -z (down), grasp +x = world x rotated by yaw about z
    R = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
    T = np.tile(np.eye(4), (len(y), 1, 1))
    T[:, :3, :3] = R
    T[:, 0, 3] = 0.0
    T[:, 1, 3] = y
    T[:, 2, 3] = REGION_Z + height
    return torch.as_tensor(T)


def hat(w: torch.Tensor) -> torch.Tensor:
    """Skew matrices (B, 3, 3) of vectors (B, 3)."""
    zero = torch.zeros_like(w[:, 0])
    return torch.stack(
        [
            torch.stack([zero, -w[:, 2], w[:, 1]], -1),
            torch.stack([w[:, 2], zero, -w[:, 0]], -1),
            torch.stack([-w[:, 1], w[:, 0], zero], -1),
        ],
        -2,
    )


def se3_exp(delta: torch.Tensor) -> torch.Tensor:
    """Exp of twists (B, 6) = (translation v, rotation vector w) → (B, 4, 4), via the series of
    the 4x4 matrix exponential (exact to float64 for the small steps the tests take)."""
    X = torch.zeros(delta.shape[0], 4, 4, dtype=delta.dtype)
    X[:, :3, :3] = hat(delta[:, 3:])
    X[:, :3, 3] = delta[:, :3]
    return torch.linalg.matrix_exp(X)
