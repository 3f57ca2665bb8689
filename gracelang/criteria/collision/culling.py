"""Which (grasp, box, point) pairs can matter to the smooth minimum: a sphere-tree descent.

The smooth minimum of `point_boxes` only needs the pairs with sd < min(m + KEEP·τ, H) + 1e-5
(m the grasp's hard minimum, H the horizon). The descent finds exactly those without visiting
every point near the hand. The root cells within reach of a sphere around the hand come from a
KD-tree; then, level by level, each (grasp, cell) entry gets s, the float32 signed distance of
the cell's representative to the nearest of the grasp's boxes. U = min(H, min s) over the
grasp's entries so far bounds m from above (representatives are points of the cloud); a cell
with s - r ≥ min(U + KEEP·τ, H) + 1e-5 holds no needed pair (sd is 1-Lipschitz), the others
are replaced by their children. On the points, the hard minimum and the kept pairs are those
the all-pairs float32 screen would give. One entry serves all K boxes: they overlap, and a
(3, K, P) block costs little more than one box.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree

from gracelang.criteria.collision.sphere_tree import SphereTree

KEEP = 30.0  # pairs within KEEP·τ of the hard minimum are kept for the differentiable pass
SLACK = 1e-5  # [m] on every threshold: covers the float32 rounding of the screens


def grasp_frames(T_world_grasp: np.ndarray) -> torch.Tensor:
    """(12, B) float32 rows: the grasp rotation (row-major, 9 rows) and origin (3)."""
    B = len(T_world_grasp)
    rows = np.concatenate([T_world_grasp[:, :3, :3].reshape(B, 9), T_world_grasp[:, :3, 3]], 1)
    return torch.from_numpy(np.ascontiguousarray(rows.T, dtype=np.float32))


def hand_distances(
    frames: torch.Tensor, grasp: torch.Tensor, x: torch.Tensor, boxes: torch.Tensor
) -> torch.Tensor:
    """Float32 signed distances (K, P) of points x (3 or more rows, P) to the K boxes of the
    grasps frames[:, grasp]; boxes (2, 3, K, 1) holds the boxes' centres and half extents.

    One rotation per pair, then all boxes at once: reductions over the leading axis of a
    (3, K, P) block are as fast as row operations.
    """
    f = torch.index_select(frames, 1, grasp)  # (12, P)
    d = x[:3] - f[9:]  # (3, P) world offset from the grasp origin
    u = (f[:9].view(3, 3, -1) * d[:, None]).sum(0)  # (3, P) grasp-frame coordinates Rᵀ d
    q = (u[:, None] - boxes[0]).abs_().sub_(boxes[1])  # (3, K, P)
    inside = q.amax(0).clamp_(max=0.0)
    return q.clamp_(min=0.0).square_().sum(0).sqrt_().add_(inside)


def root_entries(
    tree: SphereTree, T_world_grasp: np.ndarray, centers: np.ndarray, halves: np.ndarray, H: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """(grasp, root cell) pairs whose spheres come within H of the sphere around the hand."""
    lo, hi = (centers - halves).min(0), (centers + halves).max(0)  # the boxes' hull
    reach = np.linalg.norm(hi - lo) / 2 + H + tree.root_radius + SLACK
    world = T_world_grasp[:, :3, :3] @ ((lo + hi) / 2) + T_world_grasp[:, :3, 3]  # (B, 3)
    grasps = cKDTree(world, balanced_tree=False, compact_nodes=False)  # queried once
    pairs = grasps.sparse_distance_matrix(tree.roots, reach, output_type="ndarray")
    grasp, cell = (torch.from_numpy(pairs[c].astype(np.int64)) for c in ("i", "j"))
    return grasp, cell


def near_pairs(
    tree: SphereTree,
    T_world_grasp: np.ndarray,
    centers: np.ndarray,
    halves: np.ndarray,
    tau: float,
    horizon: float,
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(grasp, box, point) index arrays (P,) of the pairs the smooth minimum needs."""
    frames = grasp_frames(T_world_grasp)
    boxes = torch.from_numpy(np.stack([centers.T, halves.T])[..., None].astype(np.float32))
    grasp, cell = root_entries(tree, T_world_grasp, centers, halves, horizon)
    bound = torch.full((len(T_world_grasp),), horizon, dtype=torch.float32)  # U per grasp
    for level in tree.levels:
        spheres = torch.index_select(level.spheres, 1, cell)  # (4, P)
        sd = hand_distances(frames, grasp, spheres, boxes).amin(0)  # nearest box
        bound = bound.scatter_reduce(0, grasp, sd, reduce="amin")
        limit = _limit(bound, tau, horizon)
        keep = torch.nonzero(sd.sub_(spheres[3]) < limit.index_select(0, grasp))[:, 0]  # s - r
        start, count = torch.index_select(level.children, 1, cell.index_select(0, keep))
        grasp, cell = _children(grasp.index_select(0, keep), start, count)
    sd = hand_distances(frames, grasp, torch.index_select(tree.points32, 1, cell), boxes)
    limit = _limit(bound.scatter_reduce(0, grasp, sd.amin(0), reduce="amin"), tau, horizon)
    box, keep = torch.nonzero(sd < limit.index_select(0, grasp)).unbind(1)
    return grasp.index_select(0, keep), box, cell.index_select(0, keep)


def _limit(bound: torch.Tensor, tau: float, horizon: float) -> torch.Tensor:
    """Per grasp (B,): distances below min(U + KEEP·τ, H) + SLACK may be needed."""
    return (bound + KEEP * tau).clamp_(max=horizon).add_(SLACK)


def _children(
    entry: torch.Tensor, start: torch.Tensor, count: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor]:
    """Replace each (entry, cell) by (entry, child) for its `count` children from `start`."""
    total = int(count.sum())
    parent = torch.repeat_interleave(count, output_size=total)  # (total,) index of the parent
    first = torch.cumsum(count, 0).sub_(count)  # where each parent's children begin
    child = torch.arange(total).add_(start.sub_(first).index_select(0, parent))
    return entry.index_select(0, parent), child
