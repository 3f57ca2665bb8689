"""A box-shaped object cloud with outward normals and grasps on it, for the stability tests."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.context import Context
from gracelang.geometry.gripper import TCP_OFFSET

BOX_HALF = np.array([0.02, 0.04, 0.06])  # [m] a 4 cm wide, 8 cm deep, 12 cm tall carton


def box_cloud(n: int = 1500, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 3) [m] on the surface of a box centred at the origin, and outward normals."""
    rng = np.random.default_rng(seed)
    areas = np.array(
        [BOX_HALF[1] * BOX_HALF[2], BOX_HALF[0] * BOX_HALF[2], BOX_HALF[0] * BOX_HALF[1]]
    )
    axis = rng.choice(3, size=n, p=areas / areas.sum())
    sign = rng.choice([-1.0, 1.0], size=n)
    points = rng.uniform(-1, 1, size=(n, 3)) * BOX_HALF
    points[np.arange(n), axis] = sign * BOX_HALF[axis]
    normals = np.zeros((n, 3))
    normals[np.arange(n), axis] = sign
    return points, normals


def box_context(n: int = 1500, seed: int = 0) -> Context:
    points, normals = box_cloud(n, seed)
    return Context.from_arrays(points, object_normals=normals, object_kind="box")


def grasp(centre, approach, closing) -> np.ndarray:
    """(4, 4) grasp with the TCP at `centre`, +z along `approach`, +x along `closing`."""
    z = np.asarray(approach, float) / np.linalg.norm(approach)
    x = np.asarray(closing, float)
    x = x - x.dot(z) * z
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = np.asarray(centre, float) - TCP_OFFSET * z
    return T


def good_grasp() -> np.ndarray:
    """Down onto the top of the box, closing across its 4 cm width, 2 cm deep."""
    return grasp([0.0, 0.0, 0.04], [0, 0, -1], [1, 0, 0])


def poor_grasps() -> np.ndarray:
    """(3, 4, 4): beside the box (misses it), across the 8 cm depth (too wide), closing 45° off
    the face normals (outside the friction cone for μ = 0.5)."""
    tilt = np.array([np.cos(np.radians(45)), np.sin(np.radians(45)), 0.0])
    return np.stack(
        [
            grasp([0.0, 0.07, 0.04], [0, 0, -1], [1, 0, 0]),
            grasp([0.0, 0.0, 0.04], [0, 0, -1], [0, 1, 0]),
            grasp([0.0, 0.0, 0.04], [0, 0, -1], tilt),
        ]
    )


def tensor(T: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(np.asarray(T, dtype=np.float64).reshape(-1, 4, 4).copy())


def poor_start() -> np.ndarray:
    """Off-centre, tilted and closing 40° off the face normals: low p, but a gradient to follow."""
    closing = [np.cos(np.radians(40)), np.sin(np.radians(40)), 0.0]
    return grasp([0.006, 0.01, 0.05], [0.2, 0, -1], closing)
