"""The scene as engine objects plus oriented bounding boxes for a vectorised broad phase.

Built once per (context, engine, resolution) and kept in `Context.cache`. Each object carries its
world pose and an OBB (centre, rotation, half extents) that encloses it, so that a lower bound on
every (grasp, gripper piece, object) distance can be computed for the whole batch in numpy and
most exact distance calls skipped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from gracelang.criteria.collision.engines import DistanceEngine

if TYPE_CHECKING:
    from gracelang.context import Context


@dataclass(frozen=True)
class SceneObjects:
    """Engine handles with their poses (O, 4, 4) and enclosing OBBs."""

    handles: tuple[Any, ...]
    T_world_object: np.ndarray  # (O, 4, 4)
    obb_center: np.ndarray  # (O, 3) world
    obb_rotation: np.ndarray  # (O, 3, 3) world <- box
    obb_half: np.ndarray  # (O, 3) [m]
    kinds: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.handles)


def _aabb(points: np.ndarray, margin: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = points.min(0) - margin, points.max(0) + margin
    return (lo + hi) / 2, (hi - lo) / 2


def build_scene(context: Context, engine: DistanceEngine, resolution: float) -> SceneObjects:
    """Scene boxes and meshes if the context has any, else an octree of the environment cloud."""
    handles, poses, centers, rotations, halves, kinds = [], [], [], [], [], []
    for box in context.scene.boxes:
        T = np.asarray(box.T_world_box, dtype=float)
        handles.append(engine.box(np.asarray(box.half_extents, dtype=float)))
        poses.append(T)
        centers.append(T[:3, 3])
        rotations.append(T[:3, :3])
        halves.append(np.asarray(box.half_extents, dtype=float))
        kinds.append("box")
    for mesh in context.scene.meshes:
        vertices = np.asarray(mesh.vertices, dtype=float)
        handles.append(engine.mesh(vertices, np.asarray(mesh.faces)))
        center, half = _aabb(vertices)
        poses.append(np.eye(4))
        centers.append(center)
        rotations.append(np.eye(3))
        halves.append(half)
        kinds.append("mesh")
    cloud = context.environment_points
    if not handles and cloud is not None and len(cloud):
        handles.append(engine.octree(cloud, resolution))
        center, half = _aabb(cloud, resolution)
        poses.append(np.eye(4))
        centers.append(center)
        rotations.append(np.eye(3))
        halves.append(half)
        kinds.append("octree")
    if not handles:
        return SceneObjects(
            (), np.zeros((0, 4, 4)), np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros((0, 3)), ()
        )
    return SceneObjects(
        tuple(handles),
        np.stack(poses),
        np.stack(centers),
        np.stack(rotations),
        np.stack(halves),
        tuple(kinds),
    )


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
