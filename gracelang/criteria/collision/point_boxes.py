"""Signed distances from obstacle points to the gripper boxes, then a smooth minimum.

For grasp b with pose (R_b, t_b) and box k (centre c_k, half extents h_k, grasp frame), a world
point x has local coordinates u = R_bᵀ(x - t_b) - c_k and signed distance
sd = ‖max(|u| - h_k, 0)‖ + min(max_i(|u_i| - h_k,i), 0)   (negative inside).
The smooth minimum over all (point, box) pairs of a grasp, with the horizon H as one more term, is
d_min = -τ log(Σ exp(-sd/τ) + exp(-H/τ)).

Only the pairs with sd < min(m + KEEP·τ, H) + 1e-5 m enter the differentiable float64 pass
(m the grasp's hard minimum); `culling` finds exactly those with a sphere tree. Against
`brute_force_min` (all pairs, same formula; tested): every skipped term is at most e^-KEEP
times the largest one when m < H - KEEP·τ, so there |d_min - brute force| ≤ τ·N·e^-KEEP
(N pairs; ~1e-13·N·τ), and the gradients agree to the same relative order. Otherwise both
values lie in [H - (KEEP + ln N)·τ, H], where the criterion's logit is already saturated.
"""

from __future__ import annotations

import numpy as np
import torch

from gracelang.criteria.collision import culling
from gracelang.criteria.collision.culling import KEEP
from gracelang.criteria.collision.sphere_tree import SphereTree
from gracelang.geometry.box_distance import box_signed_distance

__all__ = [
    "KEEP",
    "box_signed_distance",
    "brute_force_min",
    "pair_distances",
    "smooth_min",
    "smooth_min_distance",
]
CHUNK = 2048  # grasps per chunk: bounds the memory of the pair arrays, fastest near 2048


def pair_distances(
    T_world_grasp: torch.Tensor,
    points: torch.Tensor,
    centers: torch.Tensor,
    halves: torch.Tensor,
    pairs: tuple[torch.Tensor, torch.Tensor, torch.Tensor],
) -> torch.Tensor:
    """Signed distances (P,) [m] of the given (grasp, box, point) pairs, differentiable in T.

    Gathers whole rows (dim 0) and unbinds them: in float64, gathering or scattering along
    dim 1 of a (12, B) table is several times slower, forwards and backwards.
    """
    g, k, m = pairs
    B, K = T_world_grasp.shape[0], centers.shape[0]
    R = T_world_grasp[:, :3, :3]  # (B, 3, 3)
    origin = torch.matmul(R, centers.T).transpose(1, 2) + T_world_grasp[:, None, :3, 3]  # (B, K, 3)
    table = torch.cat([R.reshape(B, 1, 9).expand(B, K, 9), origin], 2).reshape(B * K, 12)
    f = torch.index_select(table, 0, g * K + k).unbind(1)  # 12 × (P,): box rotation, centre
    x = torch.index_select(points, 0, m).unbind(1)  # 3 × (P,), constant
    h = torch.index_select(halves, 0, k).unbind(1)
    d0, d1, d2 = x[0] - f[9], x[1] - f[10], x[2] - f[11]
    u = [d0 * f[j] + d1 * f[3 + j] + d2 * f[6 + j] for j in range(3)]  # Rᵀ (x - t - R c_k)
    return box_signed_distance(u, h)


def smooth_min(
    sd: torch.Tensor, grasp: torch.Tensor, n_grasps: int, tau: float, horizon: float
) -> torch.Tensor:
    """-τ log(Σ_pairs exp(-sd/τ) + exp(-H/τ)) per grasp (B,), stable (shifted by the minimum)."""
    full = torch.full((n_grasps,), horizon, dtype=sd.dtype)
    with torch.no_grad():
        shift = full.scatter_reduce(0, grasp, sd.detach(), reduce="amin", include_self=True)
    terms = torch.exp(-(sd - torch.index_select(shift, 0, grasp)) / tau)
    total = torch.exp(-(full - shift) / tau).index_add(0, grasp, terms)
    return shift - tau * torch.log(total)


def smooth_min_distance(
    T_world_grasp: torch.Tensor,
    tree: SphereTree,
    centers: np.ndarray,
    halves: np.ndarray,
    tau: float,
    horizon: float,
) -> torch.Tensor:
    """d_min (B,) [m] of each grasp's boxes to the cloud, capped smoothly at `horizon`."""
    out = []
    c_t, h_t = torch.from_numpy(centers), torch.from_numpy(halves)
    for start in range(0, T_world_grasp.shape[0], CHUNK):
        T = T_world_grasp[start : start + CHUNK]
        with torch.no_grad():
            pairs = culling.near_pairs(tree, T.detach().numpy(), centers, halves, tau, horizon)
        sd = pair_distances(T, tree.points, c_t, h_t, pairs)
        out.append(smooth_min(sd, pairs[0], T.shape[0], tau, horizon))
    return torch.cat(out) if out else T_world_grasp.new_zeros(0)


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
