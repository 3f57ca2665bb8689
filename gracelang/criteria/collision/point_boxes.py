"""Signed distances from environment points to the gripper boxes, culled, then a smooth minimum.

For grasp b with pose (R_b, t_b) and box k (centre c_k, half extents h_k, grasp frame), a world
point x has local coordinates u = R_bᵀ(x - t_b) - c_k and signed distance
sd = ‖max(|u| - h_k, 0)‖ + min(max_i(|u_i| - h_k,i), 0)   (negative inside).
The smooth minimum over all (point, box) pairs of a grasp, with the horizon H as one more term, is
d_min = -τ log(Σ exp(-sd/τ) + exp(-H/τ)).

Exactness of the culling, against `brute_force_min` (all pairs, same formula; tested): pairs
outside a box's bounding sphere grown by H have sd > H, and a float32 screening pass keeps only
pairs with sd < min(m + KEEP·τ, H) + 1e-5 m for the differentiable float64 pass (m the grasp's
hard minimum). Every skipped term is at most e^-KEEP times the largest one when m < H - KEEP·τ,
so there |d_min - brute force| ≤ τ·N·e^-KEEP (N pairs; ~1e-13·N·τ). Otherwise both values lie in
[H - (KEEP + ln N)·τ, H], where the criterion's logit is already saturated.
"""

from __future__ import annotations

import numpy as np
import torch
from scipy.spatial import cKDTree

KEEP = 30.0  # pairs within KEEP·τ of the hard minimum are kept for the differentiable pass
CHUNK = 4096  # grasps per chunk, bounds the memory of the pair arrays


def box_signed_distance(u: torch.Tensor, half: torch.Tensor) -> torch.Tensor:
    """Signed distance (P,) of local points u (3, P) to boxes of half extents (3, P).

    Struct-of-arrays layout (one contiguous row per coordinate): reductions over a trailing
    axis of size 3 are an order of magnitude slower in torch than three row operations.
    """
    q0, q1, q2 = (u[j].abs() - half[j] for j in range(3))
    o0, o1, o2 = q0.clamp(min=0.0), q1.clamp(min=0.0), q2.clamp(min=0.0)
    sq = o0 * o0 + o1 * o1 + o2 * o2
    # ‖outside‖ with a safe gradient at 0 (points inside the box or on a face plane)
    out_norm = torch.where(sq > 0, sq.clamp(min=1e-300).sqrt(), torch.zeros_like(sq))
    return out_norm + torch.maximum(torch.maximum(q0, q1), q2).clamp(max=0.0)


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


def pair_distances(
    T_world_grasp: torch.Tensor,
    points: torch.Tensor,
    centers: torch.Tensor,
    halves: torch.Tensor,
    pairs: tuple[torch.Tensor, torch.Tensor, torch.Tensor],
) -> torch.Tensor:
    """Signed distances (P,) [m] of the given (grasp, box, point) pairs, differentiable in T."""
    g, k, m = pairs
    frames = T_world_grasp[:, :3, :].reshape(-1, 12).T  # (12, B): R row-major, then t
    f = torch.index_select(frames, 1, g)  # (12, P)
    x = torch.index_select(points.T, 1, m)  # (3, P)
    d0, d1, d2 = x[0] - f[3], x[1] - f[7], x[2] - f[11]
    # u = Rᵀ (x - t) - c_k, one row per grasp-frame axis
    c, h = centers.T[:, k], halves.T[:, k]  # (3, P)
    u = torch.stack([d0 * f[j] + d1 * f[4 + j] + d2 * f[8 + j] - c[j] for j in range(3)])
    return box_signed_distance(u, h)


def smooth_min(
    sd: torch.Tensor, grasp: torch.Tensor, n_grasps: int, tau: float, horizon: float
) -> torch.Tensor:
    """-τ log(Σ_pairs exp(-sd/τ) + exp(-H/τ)) per grasp (B,), stable (shifted by the minimum)."""
    full = torch.full((n_grasps,), horizon, dtype=sd.dtype)
    with torch.no_grad():
        shift = full.scatter_reduce(0, grasp, sd.detach(), reduce="amin", include_self=True)
    terms = torch.exp(-(sd - shift[grasp]) / tau)
    total = torch.exp(-(full - shift) / tau).index_add(0, grasp, terms)
    return shift - tau * torch.log(total)


def smooth_min_distance(
    T_world_grasp: torch.Tensor,
    tree: cKDTree,
    points: torch.Tensor,
    centers: np.ndarray,
    halves: np.ndarray,
    tau: float,
    horizon: float,
) -> torch.Tensor:
    """d_min (B,) [m] of each grasp's boxes to the cloud, capped smoothly at `horizon`."""
    out = []
    for start in range(0, T_world_grasp.shape[0], CHUNK):
        T = T_world_grasp[start : start + CHUNK]
        out.append(_chunk(T, tree, points, centers, halves, tau, horizon))
    return torch.cat(out) if out else T_world_grasp.new_zeros(0)


def screen(frames: torch.Tensor, points: torch.Tensor, center, half, g, m) -> torch.Tensor:
    """Float32 signed distances (P,) of pairs (g, m) to one box: the cheap first pass.

    frames (12, B) and points (3, M) float32, struct-of-arrays; center, half (3,) floats.
    """
    f = torch.index_select(frames, 1, g)  # 2-3x faster than frames[:, g] here
    x = torch.index_select(points, 1, m)
    d0, d1, d2 = x[0] - f[3], x[1] - f[7], x[2] - f[11]
    q = [(d0 * f[j] + d1 * f[4 + j] + d2 * f[8 + j] - center[j]).abs_() - half[j] for j in range(3)]
    sq = sum(qj.clamp(min=0.0).square() for qj in q)
    return sq.sqrt_() + torch.maximum(torch.maximum(q[0], q[1]), q[2]).clamp_(max=0.0)


def _chunk(T, tree, points, centers, halves, tau, horizon) -> torch.Tensor:
    radii = np.linalg.norm(halves, axis=1) + horizon
    T_np = T.detach().numpy()
    frames32 = torch.from_numpy(T_np[:, :3, :].reshape(-1, 12).T.astype(np.float32))
    points32 = points.T.float().contiguous()
    B = T.shape[0]
    grasps, boxes, pts, screened = [], [], [], []
    with torch.no_grad():
        for k in range(len(centers)):
            g, _, m = candidate_pairs(tree, T_np, centers[k : k + 1], radii[k : k + 1])
            g, m = torch.from_numpy(g), torch.from_numpy(m)
            screened.append(screen(frames32, points32, centers[k], halves[k], g, m))
            grasps.append(g)
            pts.append(m)
            boxes.append(torch.full_like(g, k))
        g, k, m = torch.cat(grasps), torch.cat(boxes), torch.cat(pts)
        sd = torch.cat(screened).double()
        hard = torch.full((B,), horizon, dtype=sd.dtype).scatter_reduce(
            0, g, sd, reduce="amin", include_self=True
        )
        # 1e-5 m covers the float32 rounding of the screen (coordinates of a few metres)
        keep = torch.nonzero(sd < torch.clamp(hard[g] + KEEP * tau, max=horizon) + 1e-5)[:, 0]
    kept = (g[keep], k[keep], m[keep])
    c_t, h_t = torch.from_numpy(centers), torch.from_numpy(halves)
    sd_kept = pair_distances(T, points, c_t, h_t, kept)
    return smooth_min(sd_kept, kept[0], B, tau, horizon)


def brute_force_min(
    T_world_grasp: torch.Tensor,
    points: torch.Tensor,
    centers: np.ndarray,
    halves: np.ndarray,
    tau: float,
    horizon: float,
) -> torch.Tensor:
    """The same d_min from every (point, box) pair, for tests: O(B·M·K) memory."""
    B, M, K = T_world_grasp.shape[0], points.shape[0], len(centers)
    g = torch.arange(B).repeat_interleave(M * K)
    k = torch.arange(K).repeat_interleave(M).repeat(B)
    m = torch.arange(M).repeat(B * K)
    sd = pair_distances(
        T_world_grasp, points, torch.from_numpy(centers), torch.from_numpy(halves), (g, k, m)
    )
    return smooth_min(sd, g, B, tau, horizon)
