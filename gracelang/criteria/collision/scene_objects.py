"""The scene as engine objects plus what a vectorised broad phase needs to skip most of them.

Built once per (context, engine, resolution) and kept in `Context.cache`. Boxes and meshes carry
an enclosing OBB: a lower bound on every (grasp, gripper piece, object) distance is then one
numpy expression for the whole batch. An environment cloud is cut into tiles with one octree
each; their lower bounds come from the float32 point-to-box distances of `box_screen` (a voxel
lies within one voxel diagonal of a point it holds), which are tight enough that coal is called
about once per grasp instead of once per nearby tile.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import torch
from scipy.spatial import cKDTree

from gracelang.criteria.collision import box_screen
from gracelang.criteria.collision.engines import DistanceEngine

if TYPE_CHECKING:
    from gracelang.context import Context

TILE = 0.1  # [m] edge of the cubes the environment cloud is cut into, one octree each


@dataclass(frozen=True)
class SceneObjects:
    """Engine handles with their poses (O, 4, 4), enclosing OBBs, and the tiled cloud if any."""

    handles: tuple[Any, ...]
    T_world_object: np.ndarray  # (O, 4, 4)
    obb_center: np.ndarray  # (O, 3) world
    obb_rotation: np.ndarray  # (O, 3, 3) world <- box
    obb_half: np.ndarray  # (O, 3) [m]
    kinds: tuple[str, ...]
    cloud_tree: cKDTree | None = None  # KD-tree of the environment cloud (octree scenes)
    cloud_tile: np.ndarray | None = None  # (M,) object index of each cloud point
    resolution: float = 0.0  # [m] octree voxel edge

    def __len__(self) -> int:
        return len(self.handles)


def _aabb(points: np.ndarray, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = points.min(0) - margin, points.max(0) + margin
    return (lo + hi) / 2, (hi - lo) / 2


def _tiles(points: np.ndarray) -> tuple[list[np.ndarray], np.ndarray]:
    """(points of each tile, tile index (M,) of each point) for cubes of edge TILE."""
    keys = np.floor(points / TILE).astype(np.int64)
    _, tile = np.unique(keys, axis=0, return_inverse=True)
    tile = tile.reshape(-1)
    order = np.argsort(tile, kind="stable")
    splits = np.flatnonzero(np.diff(tile[order])) + 1
    return np.split(points[order], splits), tile


def build_scene(context: Context, engine: DistanceEngine, resolution: float) -> SceneObjects:
    """Scene boxes and meshes if the context has any, else octrees of the environment cloud."""
    items: list[tuple[Any, np.ndarray, np.ndarray, np.ndarray, np.ndarray, str]] = []
    for box in context.scene.boxes:
        T = np.asarray(box.T_world_box, dtype=float)
        half = np.asarray(box.half_extents, dtype=float)
        items.append((engine.box(half), T, T[:3, 3], T[:3, :3], half, "box"))
    for mesh in context.scene.meshes:
        vertices = np.asarray(mesh.vertices, dtype=float)
        center, half = _aabb(vertices)
        handle = engine.mesh(vertices, np.asarray(mesh.faces))
        items.append((handle, np.eye(4), center, np.eye(3), half, "mesh"))
    cloud = context.environment_points
    tree, tile_of = None, None
    if not items and cloud is not None and len(cloud):
        tiles, tile_of = _tiles(cloud)
        tree = cKDTree(cloud)
        for points in tiles:
            center, half = _aabb(points, resolution)
            handle = engine.octree(points, resolution)
            items.append((handle, np.eye(4), center, np.eye(3), half, "octree"))
    if not items:
        empty = (np.zeros((0, 4, 4)), np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros((0, 3)))
        return SceneObjects((), *empty, ())
    handles, poses, centers, rotations, halves, kinds = zip(*items, strict=True)
    return SceneObjects(
        tuple(handles), np.stack(poses), np.stack(centers), np.stack(rotations),
        np.stack(halves), tuple(kinds), tree, tile_of, float(resolution),
    )  # fmt: skip


def lower_bounds(
    piece_centers_world: np.ndarray, piece_radii: np.ndarray, scene: SceneObjects
) -> np.ndarray:
    """(B, K, O) lower bounds on piece-object distances: sd(piece centre, OBB) - piece radius.

    piece_centers_world (B, K, 3), piece_radii (K,) bounding-sphere radii of the pieces.
    """
    rel = piece_centers_world[:, :, None, :] - scene.obb_center  # (B, K, O, 3)
    local = np.einsum("bkoi,oij->bkoj", rel, scene.obb_rotation)  # Rᵀ rel
    q = np.abs(local) - scene.obb_half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=-1)
    signed = outside + np.minimum(q.max(-1), 0.0)
    return signed - piece_radii[None, :, None]


def cloud_lower_bounds(
    T_world_grasp: np.ndarray,
    centers: np.ndarray,
    halves: np.ndarray,
    scene: SceneObjects,
    horizon: float,
) -> np.ndarray:
    """(B, K, O) lower bounds for octree tiles: min point-to-piece distance - voxel diagonal.

    A tile with no point within reach of a piece gets +inf (it cannot beat the horizon).
    """
    assert scene.cloud_tree is not None and scene.cloud_tile is not None
    B, K, n_obj = len(T_world_grasp), len(centers), len(scene)
    slack = np.sqrt(3.0) * scene.resolution + 1e-5  # + float32 rounding of the screen
    frames = box_screen.box_frames(T_world_grasp, centers, halves)  # (15, B·K)
    points = torch.from_numpy(scene.cloud_tree.data.T.astype(np.float32))
    tile = torch.from_numpy(scene.cloud_tile)
    bounds = np.full((B, K, n_obj), np.inf)
    radii = np.linalg.norm(halves, axis=1) + horizon + slack
    for k in range(K):
        g, _, m = box_screen.candidate_pairs(
            scene.cloud_tree, T_world_grasp, centers[k : k + 1], radii[k : k + 1]
        )
        if len(g) == 0:
            continue
        grasp_rows, point_rows = torch.from_numpy(g), torch.from_numpy(m)
        selected = torch.index_select(points, 1, point_rows)
        sd = box_screen.screen(frames, grasp_rows * K + k, selected)
        flat = torch.full((B * n_obj,), float("inf"), dtype=sd.dtype).scatter_reduce(
            0, grasp_rows * n_obj + tile[point_rows], sd, reduce="amin", include_self=True
        )
        bounds[:, k, :] = flat.reshape(B, n_obj).double().numpy() - slack
    return bounds
