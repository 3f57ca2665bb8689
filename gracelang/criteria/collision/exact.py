"""`collision.coal`: exact distances between the gripper and the scene geometry."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.collision.engines import make_engine
from gracelang.criteria.collision.scene_objects import (
    SceneObjects,
    build_scene,
    cloud_lower_bounds,
    lower_bounds,
)
from gracelang.criteria.hand import context_hand, hand_opening, or_hand
from gracelang.criteria.registry import register
from gracelang.geometry.gripper import GripperModel
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

SATURATION = 20.0  # logit at the horizon; pairs farther than that are not computed exactly


@register("collision.coal")
class ExactCollision(Criterion):
    """Exact clearance with coal (or python-fcl): p = σ(C (d_min - clearance)).

    d_min is the smallest signed distance between the gripper's convex pieces (the context
    robot's palm, fingers at `opening`, its max opening by default, and wrist: the boxes of
    `gracelang.geometry.gripper.gripper_model`, grown by `padding`, the gripper's by default)
    and the scene's collision geometry: the context's scene boxes and meshes, or, when it has
    none, an octree (`resolution`) of the environment cloud. d_min is capped at the horizon
    H = clearance + SATURATION / C.

    Broad phase: a vectorised lower bound (piece bounding sphere vs object OBB) orders the pairs of
    each grasp and skips those that cannot beat the best distance so far or H.
    Gradient from the witness points: with n the unit normal from the gripper's witness p_g to the
    scene's, dd = -n · dp_g, and p_g moves with the grasp as T · u (u fixed in the grasp frame).
    """

    params = builtin_params("collision.coal")

    def __init__(self, **values: object) -> None:
        super().__init__(**values)
        self._engine = make_engine(self.settings["engine"])
        self._hand: GripperModel | None = None  # the gripper the pieces below are of
        self._centers, self._halves, self._pieces = np.zeros((0, 3)), np.zeros((0, 3)), ()

    def _pose_hand(self, hand: GripperModel) -> None:
        """The gripper's boxes (K, 3) [m] and engine pieces, rebuilt when the robot changes."""
        if hand is self._hand:
            return
        opening = hand_opening(self.name, self.settings["opening"], hand)
        padding = or_hand(self.settings["padding"], hand.default_padding)
        self._centers, self._halves = hand.box_arrays(opening, padding, wrist=True)
        for sweep in hand.closing_sweep(opening, padding):  # where a linkage's tips close
            self._centers = np.vstack([self._centers, sweep.center])
            self._halves = np.vstack([self._halves, sweep.half_extents])
        self._pieces = tuple(self._engine.box(h) for h in self._halves)
        self._hand = hand

    @property
    def horizon(self) -> float:
        return float(self.settings["clearance"] + SATURATION / self.settings["sharpness"])

    def _scene(self, context: Context) -> SceneObjects:
        key = ("collision.coal/scene", self.settings["engine"], self.settings["resolution"])
        cached = context.cache.get(key)
        stamp = (id(context.scene), id(context.environment_points))
        if cached is None or cached[0] != stamp:
            cached = (stamp, build_scene(context, self._engine, self.settings["resolution"]))
            context.cache[key] = cached
        return cached[1]

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d_min (B,) [m], capped at the horizon, differentiable w.r.t. the grasps."""
        require_grasps(T_world_grasp, self.name)
        self._pose_hand(context_hand(context))
        scene = self._scene(context)
        T = T_world_grasp.detach().numpy()
        d, local, normal = self._exact(T, scene)  # (B,), (B, 3) grasp frame, (B, 3) world
        witness = (T_world_grasp[:, :3, :3] @ torch.from_numpy(local)[:, :, None])[:, :, 0]
        witness = witness + T_world_grasp[:, :3, 3]  # p_g(T), equal to the witness in value
        moved = witness - torch.from_numpy(
            np.einsum("bij,bj->bi", T[:, :3, :3], local) + T[:, :3, 3]
        )
        return torch.from_numpy(d) - (torch.from_numpy(normal) * moved).sum(-1)

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        d_min = self.distances(T_world_grasp, context)
        return self.settings["sharpness"] * (d_min - self.settings["clearance"])

    def _exact(self, T: np.ndarray, scene: SceneObjects):
        """Per grasp: d_min, the gripper witness in the grasp frame, the normal to the scene."""
        B, H = len(T), self.horizon
        d = np.full(B, H)
        piece = np.zeros(B, dtype=np.int64)
        witnesses = np.zeros((2, B, 3))
        if len(scene) and B:
            self._narrow_phase(T, scene, d, piece, witnesses)
        return (d, *self._witness(T, d, piece, witnesses))

    def _narrow_phase(self, T, scene, d, piece, witnesses) -> None:
        """Exact distances pair by pair (coal and fcl take one pair per call), best first."""
        piece_T = np.tile(T[:, None], (1, len(self._centers), 1, 1))  # (B, K, 4, 4)
        piece_T[:, :, :3, 3] += np.einsum("bij,kj->bki", T[:, :3, :3], self._centers)
        if scene.cloud_tree is not None:
            bounds = cloud_lower_bounds(T, self._centers, self._halves, scene, self.horizon)
        else:
            radii = np.linalg.norm(self._halves, axis=1)
            bounds = lower_bounds(piece_T[:, :, :3, 3], radii, scene)
        flat = bounds.reshape(len(T), -1)  # (B, K·O)
        order = np.argsort(flat, axis=1)
        n_obj = len(scene)
        for b in np.nonzero(flat.min(1) < d)[0]:
            for j in order[b]:
                if flat[b, j] >= d[b]:
                    break
                k, o = divmod(int(j), n_obj)
                dist, w1, w2 = self._engine.raw_distance(
                    self._pieces[k], piece_T[b, k], scene.handles[o], scene.T_world_object[o]
                )
                if dist < d[b]:
                    d[b], piece[b], witnesses[0, b], witnesses[1, b] = dist, k, w1, w2

    def _witness(self, T: np.ndarray, d: np.ndarray, piece: np.ndarray, witnesses: np.ndarray):
        """(gripper witness in the grasp frame (B, 3), unit normal gripper -> scene (B, 3)).

        The witness on the gripper is the one on its piece's surface (engines differ in order).
        """
        R, t = T[:, :3, :3], T[:, :3, 3]
        u = np.einsum("bji,nbj->nbi", R, witnesses - t)  # (2, B, 3) grasp frame
        q = np.abs(u - self._centers[piece]) - self._halves[piece]
        sd = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(-1), 0.0)  # (2, B)
        first = np.abs(sd[0]) <= np.abs(sd[1])
        u_g = np.where(first[:, None], u[0], u[1])
        p_g = np.where(first[:, None], witnesses[0], witnesses[1])
        p_s = np.where(first[:, None], witnesses[1], witnesses[0])
        ok = np.abs(d) > 1e-9
        normal = np.where(ok[:, None], (p_s - p_g) / np.where(ok, d, 1.0)[:, None], 0.0)
        return u_g, normal
