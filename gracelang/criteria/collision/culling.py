"""Which (grasp, box, point) pairs can matter to the smooth minimum: a sphere-tree descent.

The smooth minimum of `point_boxes` only needs the pairs with sd < min(m + KEEP·τ, H) + 1e-5
(m the grasp's hard minimum, H the horizon). The descent finds exactly those without visiting
every point near the hand: the roots within reach of a box come from a KD-tree; at every level
each (grasp, box, cell) entry gets the float32 signed distance s of the cell's representative;
U = min(H, min s) over the grasp's entries so far is an upper bound of m (the representatives
are points of the cloud), and a cell whose bound s - r is not below min(U + KEEP·τ, H) + 1e-5
holds no pair that is needed; the others are replaced by their children. On the points, the
hard minimum and the kept pairs are then those of the all-pairs float32 screen.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree

from gracelang.criteria.collision.sphere_tree import SphereTree

KEEP = 30.0  # pairs within KEEP·τ of the hard minimum are kept for the differentiable pass
SLACK = 1e-5  # [m] on every threshold: covers the float32 rounding of the screens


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


def root_entries(
    tree: SphereTree, T_world_grasp: np.ndarray, centers: np.ndarray, halves: np.ndarray, H: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """(entry, root cell) pairs whose spheres come within H of a box's bounding sphere."""
    K = len(centers)
    reach = np.linalg.norm(halves, axis=1) + H + tree.root_radius + SLACK
    entries, cells = [], []
    for k in range(K):
        world = T_world_grasp[:, :3, :3] @ centers[k] + T_world_grasp[:, :3, 3]  # (B, 3)
        grasps = cKDTree(world, balanced_tree=False, compact_nodes=False)  # queried once
        pairs = grasps.sparse_distance_matrix(tree.roots, reach[k], output_type="ndarray")
        entries.append(pairs["i"].astype(np.int64) * K + k)
        cells.append(pairs["j"].astype(np.int64))
    return torch.from_numpy(np.concatenate(entries)), torch.from_numpy(np.concatenate(cells))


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


def near_pairs(
    tree: SphereTree,
    T_world_grasp: np.ndarray,
    centers: np.ndarray,
    halves: np.ndarray,
    tau: float,
    horizon: float,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(grasp, box, point) index arrays (P,) of the pairs the smooth minimum needs."""
    B, K = len(T_world_grasp), len(centers)
    frames = box_frames(T_world_grasp, centers, halves)
    entry, cell = root_entries(tree, T_world_grasp, centers, halves, horizon)
    bound = torch.full((B,), horizon, dtype=torch.float32)  # U, upper bound of the hard minimum
    for level in tree.levels:
        spheres = torch.index_select(level.spheres, 1, cell)  # (4, P)
        sd = screen(frames, entry, spheres)
        bound = _lower(bound, sd, entry, K)
        limit = _limit(bound, K, tau, horizon)
        lower = sd.sub_(spheres[3])  # s - r
        keep = torch.nonzero(lower < torch.index_select(limit, 0, entry))[:, 0]
        start, count = torch.index_select(level.children, 1, cell.index_select(0, keep))
        entry, cell = _children(entry.index_select(0, keep), start, count)
    sd = screen(frames, entry, torch.index_select(tree.points32, 1, cell))
    limit = _limit(_lower(bound, sd, entry, K), K, tau, horizon)
    keep = torch.nonzero(sd < torch.index_select(limit, 0, entry))[:, 0]
    entry = entry.index_select(0, keep)
    return torch.div(entry, K, rounding_mode="floor"), entry % K, cell.index_select(0, keep)


def _lower(bound: torch.Tensor, sd: torch.Tensor, entry: torch.Tensor, K: int) -> torch.Tensor:
    """The per-grasp minimum (B,) of `bound` and the distances sd (P,) of its entries."""
    per_entry = torch.full((len(bound) * K,), float("inf")).scatter_reduce_(0, entry, sd, "amin")
    return torch.minimum(bound, per_entry.view(-1, K).amin(1))


def _limit(bound: torch.Tensor, K: int, tau: float, horizon: float) -> torch.Tensor:
    """Per entry (B·K,): distances below min(U + KEEP·τ, H) + SLACK may be needed."""
    limit = (bound + KEEP * tau).clamp_(max=horizon).add_(SLACK)
    return limit.repeat_interleave(K)


def _children(
    entry: torch.Tensor, start: torch.Tensor, count: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Replace each (entry, cell) by (entry, child) for its `count` children from `start`."""
    total = int(count.sum())
    parent = torch.repeat_interleave(count, output_size=total)  # (total,) index of the parent
    first = torch.cumsum(count, 0).sub_(count)  # where each parent's children begin
    child = torch.arange(total).add_(start.sub_(first).index_select(0, parent))
    return entry.index_select(0, parent), child
