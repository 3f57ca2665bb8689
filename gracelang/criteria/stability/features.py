"""Object points in the grasp frame, selected deterministically: the input of both classifiers.

The context's cloud is first reduced once to a *pool* (a seeded random subset, cached in the
context), then for every grasp the `points` pool points nearest to the centre of the closing
region are kept, expressed in the grasp frame. The selection is a top-k on distances, so the
same grasps, cloud and seed always give the same points (the paper's evaluator resamples at
every call, which makes its score noisy); the selected coordinates stay differentiable w.r.t.
the grasp (the selection itself is piecewise constant).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from gracelang.errors import BackendError
from gracelang.geometry.gripper import DEFAULT, GripperModel

if TYPE_CHECKING:
    from gracelang.context import Context

POOL_FACTOR = 2  # the pool holds this many times `points` cloud points (if the cloud has them)
CACHE_KEY = "stability/pool"
GATE_SOFTNESS = 0.004  # [m] `contact_gate`


def region_center(hand: GripperModel = DEFAULT) -> torch.Tensor:
    """(3,) [m] float64, the centre of a gripper's closing region in the grasp frame: where
    both classifiers look for object points."""
    return torch.tensor(hand.closing_region(hand.min_opening).center, dtype=torch.float64)


def gate_radius(hand: GripperModel = DEFAULT) -> float:
    """[m] `contact_gate`'s radius: no object point within half the opening, no contact."""
    return hand.max_opening / 2


REGION_CENTER = region_center()  # the default gripper's (the Panda's)
GATE_RADIUS = gate_radius()


def object_pool(
    context: Context, points: int, seed: int, backend: str
) -> tuple[torch.Tensor, torch.Tensor]:
    """Pool points (M, 3) [m] and unit normals (M, 3) of the object, world frame, cached."""
    cloud = context.object
    if cloud is None:
        raise BackendError(backend, "needs the object cloud (Context.object), got none")
    if cloud.normals is None:
        raise BackendError(backend, "needs object normals (ObjectCloud.normals), got none")
    key = (CACHE_KEY, points, seed)
    cached = context.cache.get(key)
    if cached is not None and cached[0] is cloud:
        return cached[1], cached[2]
    size = min(len(cloud.points), POOL_FACTOR * points)
    index = np.sort(np.random.default_rng(seed).permutation(len(cloud.points))[:size])
    normals = cloud.normals[index]
    normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
    pool = (torch.from_numpy(cloud.points[index].copy()), torch.from_numpy(normals))
    context.cache[key] = (cloud, *pool)
    return pool


def nearest_indices(
    T_world_grasp: torch.Tensor,
    pool_points: torch.Tensor,
    k: int,
    centre: torch.Tensor = REGION_CENTER,
) -> torch.Tensor:
    """(B, k') indices of the k pool points (M, 3) nearest each grasp's closing region (its
    centre `centre` (3,) in the grasp frame, the shipped weights' gripper's by default), k' ≤ M."""
    return nearest_and_indices(T_world_grasp, pool_points, k, centre)[0]


def nearest_and_indices(
    T_world_grasp: torch.Tensor,
    pool_points: torch.Tensor,
    k: int,
    centre: torch.Tensor = REGION_CENTER,
) -> tuple[torch.Tensor, torch.Tensor]:
    """(indices (B, k') of the k pool points nearest each closing region's centre, the nearest
    one of all (B,)).

    Distances are taken in the world frame, |q|² - 2 c·q (the |c|² term does not change the
    order), one matrix product for the whole batch; no gradient flows through the choice. The
    order within a row is arbitrary: NumPy's introselect finds the set in about half the time
    of `torch.topk`.
    """
    with torch.no_grad():
        centre_world = region_centre(T_world_grasp, centre)
        pool = pool_points.to(centre_world.dtype)
        d2 = (pool * pool).sum(-1) - 2.0 * centre_world @ pool.T  # (B, M)
        kk = min(k, pool_points.shape[0])
        index = np.argpartition(d2.numpy(), kk - 1, axis=1)[:, :kk]
        return torch.from_numpy(np.ascontiguousarray(index)), d2.argmin(1)


def contact_gate(
    T_world_grasp: torch.Tensor,
    pool_points: torch.Tensor,
    nearest: torch.Tensor,
    centre: torch.Tensor = REGION_CENTER,
    radius: float = GATE_RADIUS,
) -> torch.Tensor:
    """(B,) logit that some object point is near the closing region: (r - d) / s, with d the
    distance [m] from the region's centre (`centre` (3,), grasp frame) to its nearest pool
    point `nearest` (B,) (from `nearest_and_indices`), r = `radius` (`gate_radius`: half the
    opening), s = `GATE_SOFTNESS`.

    A learned classifier only ever saw grasps on objects; far from every point its output is
    an extrapolation (measured: p near 1 a metre away), which the optimizer would climb. No
    contact, no stable grasp: the gate is about +10 on the object and falls 2.5 per cm beyond.
    d is differentiable in the grasp.
    """
    centre_world = region_centre(T_world_grasp, centre)
    d = (centre_world - pool_points[nearest].to(centre_world.dtype)).norm(dim=-1)
    return (radius - d) / GATE_SOFTNESS


def region_centre(
    T_world_grasp: torch.Tensor, centre: torch.Tensor = REGION_CENTER
) -> torch.Tensor:
    """(B, 3) [m] the closing region's centre (`centre` (3,) in the grasp frame) in the world
    frame, for grasps (B, 4, 4)."""
    R, t = T_world_grasp[:, :3, :3], T_world_grasp[:, :3, 3]
    return t + R @ centre.to(R.dtype)


def select_in_grasp_frame(
    T_world_grasp: torch.Tensor,
    pool_points: torch.Tensor,
    pool_normals: torch.Tensor,
    k: int,
    centre: torch.Tensor = REGION_CENTER,
) -> tuple[torch.Tensor, torch.Tensor]:
    """The k pool points nearest the closing region (centred at `centre` in the grasp frame),
    in each grasp's frame.

    Args:
        T_world_grasp: (B, 4, 4) grasps.
        pool_points: (M, 3) [m] world frame.
        pool_normals: (M, 3) unit, world frame.
        k: points kept per grasp (all of the pool if it is smaller).

    Returns:
        points_grasp (B, k', 3) [m] and normals_grasp (B, k', 3), k' = min(k, M).
    """
    R, t = T_world_grasp[:, :3, :3], T_world_grasp[:, :3, 3]
    index = nearest_indices(T_world_grasp, pool_points, k, centre)  # (B, k')
    picked = pool_points[index].to(R.dtype)  # (B, k, 3) world
    normals = pool_normals[index].to(R.dtype)
    points_grasp = (picked - t[:, None]) @ R  # Rᵀ (p - t), row vectors
    normals_grasp = normals @ R
    return points_grasp, normals_grasp
