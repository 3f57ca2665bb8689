"""Float32 signed distances of candidate (grasp, point) pairs to one gripper box at a time.

The broad phase of `collision.coal` on a cloud uses these: a KD-tree query per box for the
candidates, then one vectorised screen. (`collision.boxes` descends a sphere tree instead,
see `culling`.)
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree


def box_frames(T_world_grasp: np.ndarray, centers: np.ndarray, halves: np.ndarray) -> torch.Tensor:
    """(15, B·K) float32 rows per (grasp, box), entry g·K + k: the box's world rotation
    (row-major, 9 rows), its world centre (3) and half extents (3)."""
    R = T_world_grasp[:, :3, :3]  # (B, 3, 3)
    box_center = (R @ centers.T).transpose(0, 2, 1) + T_world_grasp[:, None, :3, 3]  # (B, K, 3)
    B, K = len(T_world_grasp), len(centers)
    rows = np.empty((B, K, 15), dtype=np.float32)
    rows[:, :, :9] = R.reshape(B, 1, 9)
    rows[:, :, 9:12] = box_center
    rows[:, :, 12:] = halves
    return torch.from_numpy(np.ascontiguousarray(rows.reshape(B * K, 15).T))


def screen(frames: torch.Tensor, entry: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    """Float32 signed distances (P,) of points x (3 or more, P) to the boxes frames[:, entry].

    One row per coordinate and fused multiply-adds: about half the time of (3, P) blocks.
    """
    f = torch.index_select(frames, 1, entry)  # (15, P)
    d0, d1, d2 = x[0] - f[9], x[1] - f[10], x[2] - f[11]  # world offset from the box centre
    q = [  # |u_j| - h_j with u = Rᵀ d, the box coordinates
        torch.addcmul(torch.addcmul(d0 * f[j], d1, f[3 + j]), d2, f[6 + j]).abs_().sub_(f[12 + j])
        for j in range(3)
    ]
    inside = torch.maximum(torch.maximum(q[0], q[1]), q[2]).clamp_(max=0.0)
    o0, o1, o2 = (qj.clamp_(min=0.0) for qj in q)
    return torch.addcmul(torch.addcmul(o0 * o0, o1, o1), o2, o2).sqrt_().add_(inside)


def candidate_pairs(
    tree: cKDTree, T_world_grasp: np.ndarray, centers: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(grasp, box, point) index arrays of the pairs whose bounding spheres come within reach.

    radii (K,) already include the horizon; one KD-tree query per box over all grasps.
    """
    grasps, boxes, points = [], [], []
    for k in range(len(centers)):
        world = T_world_grasp[:, :3, :3] @ centers[k] + T_world_grasp[:, :3, 3]  # (B, 3)
        pairs = cKDTree(world).sparse_distance_matrix(tree, radii[k], output_type="ndarray")
        grasps.append(pairs["i"].astype(np.int64))
        points.append(pairs["j"].astype(np.int64))
        boxes.append(np.full(len(pairs), k, dtype=np.int64))
    return np.concatenate(grasps), np.concatenate(boxes), np.concatenate(points)
