"""The arm's clearance at a batch of configurations: the spheres enclosing its links against the
environment cloud and the scene's exact boxes, measured without autograd and then made
differentiable for the spheres that matter to a smooth minimum.

`collision.robot` measures it at the IK solutions of the grasp and the pre-grasp,
`execution.plan` along joint paths from the ready pose to the pre-grasp; both take the
obstacles of a context from `for_context`, built once per context and horizon, and share the
logistic, the horizon and the IK solve of `ArmClearanceCriterion`.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np
import torch
from scipy.spatial import cKDTree

from gracelang.criteria.base import Criterion
from gracelang.criteria.collision import arm_kernel, arm_spheres, robot_spheres
from gracelang.criteria.collision.culling import KEEP
from gracelang.criteria.execution import arm, ik_dls, kinematics
from gracelang.criteria.execution.arm import ArmSolution
from gracelang.criteria.execution.robot import ArmModel, arm_for
from gracelang.criteria.hand import pregrasp_distance
from gracelang.geometry import distance_bound, se3
from gracelang.geometry.box_distance import box_signed_distance
from gracelang.geometry.clouds import mesh_points, voxel_keep

if TYPE_CHECKING:
    from gracelang.context import Context


class ArmClearanceCriterion(Criterion):
    """p = σ(C (d - clearance)) on an arm clearance d [m] (`distances`), measured at or from
    the IK solutions that `execution.arm` solves once per batch for every arm criterion."""

    saturation: ClassVar[float]  # the logit at which `horizon` sits

    @property
    def horizon(self) -> float:
        """[m] where the logit reaches `saturation`: farther obstacles need no exact distance."""
        s = self.settings
        return float(
            s["clearance"] + self.saturation / s["sharpness"] + self.saturation * s["smoothing"]
        )

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        return self.settings["sharpness"] * (
            self.distances(T_world_grasp, context) - self.settings["clearance"]
        )

    @abstractmethod
    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d (B,) [m], differentiable w.r.t. the grasps (B, 4, 4)."""

    def solve(self, T_world_grasp: torch.Tensor, context: Context) -> tuple[ArmModel, ArmSolution]:
        """The context's arm and its solutions at the grasps and their pre-grasps (`pregrasp`
        back along the approach, `solver`), shared with the other arm criteria."""
        arm_model = arm_for(context.robot, self.name)
        s = self.settings
        pregrasp = pregrasp_distance(s["pregrasp"], context)
        return arm_model, arm.solve_arm(
            arm_model, T_world_grasp, context, pregrasp, str(s["solver"])
        )


def _place(R: torch.Tensor, t: torch.Tensor, local: torch.Tensor) -> torch.Tensor:
    """Points (..., K, 3) of link frames (..., K, 3, 3), (..., K, 3): R p + t, written out (a
    batch of 3 × 3 products costs more as matmuls)."""
    return (R * local[..., None, :]).sum(-1) + t


MESH_SPACING = 0.005  # [m] between the points that stand for a scene mesh (the cloud's voxel)
ON_BOX = 0.002  # [m] cloud points this close to a scene box are left to the box's exact distance
BOUND_CELL = 0.02  # [m] cell of the grid that culls far links and spheres
# points per KD-tree leaf: the near spheres' queries took 7.1 ms at 32 against 8.6 at scipy's 16
# (14,400 spheres, 20,000-point shelf cloud); 64 gave 7.4, 128 13.1
LEAF_SIZE = 32
# midpoint splits on the bounding boxes, not shrunk to the points: on a perceived gen-shelf:10
# cloud (19,839 points) the queries of arm spheres bounded by the horizon took 1.1 µs each
# against 21 µs with scipy's default median splits and compact nodes (the same answers)


def to_boxes(
    points: torch.Tensor, T_base_boxes: torch.Tensor, halves: torch.Tensor
) -> torch.Tensor:
    """(...,) signed distance of points (..., 3) to the nearest of K boxes (K, 4, 4), (K, 3)."""
    R_box, t_box = T_base_boxes[:, :3, :3], T_base_boxes[:, :3, 3]  # (K, 3, 3), (K, 3)
    # box-frame coordinates (3, N, K): Rᵀ (p - t), as one product per box
    shift = torch.einsum("kd,kdj->jk", t_box, R_box)[:, None]  # (3, 1, K)
    local = torch.einsum("nd,kdj->jnk", points.reshape(-1, 3), R_box) - shift
    sd = box_signed_distance(tuple(local), tuple(halves[:, j] for j in range(3))).amin(-1)
    return sd.reshape(points.shape[:-1])


CACHE_KEY = "collision/arm-clearance"


@dataclass(frozen=True)
class ArmDistances:
    """Each sphere's signed distance [m] at a batch of configurations, capped at the horizon,
    and what it was measured to: the nearest cloud point or the nearest scene box (indices,
    -1 for the one that is not nearer, both -1 at the horizon). No autograd: the measurement
    that `ArmClearance.differentiable` makes differentiable."""

    d: torch.Tensor  # (B, S) [m]
    point: torch.Tensor  # (B, S) int64
    box: torch.Tensor  # (B, S) int64

    def columns(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        return self.d, self.point, self.box

    def with_rows(self, rows: torch.Tensor, other: ArmDistances) -> ArmDistances:
        """These distances with `rows` replaced by `other`'s (one row each)."""
        pairs = zip(self.columns(), other.columns(), strict=True)
        return ArmDistances(*(a.index_put((rows,), b) for a, b in pairs))

    def split(self, size: int) -> list[ArmDistances]:
        """Consecutive blocks of `size` rows (one per pose)."""
        blocks = zip(*(a.split(size) for a in self.columns()), strict=True)
        return [ArmDistances(*block) for block in blocks]

    @staticmethod
    def cat(parts: Sequence[ArmDistances]) -> ArmDistances:
        return ArmDistances(
            *(torch.cat(c) for c in zip(*(p.columns() for p in parts), strict=True))
        )


class ArmClearance:
    """Distances from the arm's spheres to one environment cloud and the scene's exact boxes
    (K of them, none without scene geometry), in the robot's base frame, with the obstacles'
    `DistanceBound` that culls far spheres (`BOUND_CELL` cells, exact up to the largest
    culling ball's reach)."""

    def __init__(
        self,
        points_base: np.ndarray,
        horizon: float,
        smoothing: float,
        T_base_boxes: torch.Tensor | None = None,  # (K, 4, 4)
        box_halves: torch.Tensor | None = None,  # (K, 3) [m]
        spheres: arm_spheres.ArmSpheres | None = None,  # the Panda's without
    ):
        self.horizon, self.smoothing = horizon, smoothing
        self.spheres = arm_spheres.load() if spheres is None else spheres
        if T_base_boxes is None or box_halves is None:
            T_base_boxes, box_halves = torch.zeros((0, 4, 4)), torch.zeros((0, 3))
        self.T_base_boxes: torch.Tensor = T_base_boxes
        self.box_halves: torch.Tensor = box_halves
        self.tree = (
            cKDTree(points_base, leafsize=LEAF_SIZE, balanced_tree=False, compact_nodes=False)
            if len(points_base)
            else None
        )
        self.points = torch.from_numpy(points_base)
        margin = horizon + float(self.spheres.group_radii.max()) + BOUND_CELL
        boxes = self.T_base_boxes.numpy(), self.box_halves.numpy()
        self.bound = distance_bound.build(points_base, *boxes, margin, BOUND_CELL)
        s = self.spheres
        kernel_order = (s.link, s.centres, s.radii, s.group, s.group_link, s.group_centres)
        self._kernel_spheres = tuple(a.numpy() for a in (*kernel_order, s.group_radii))

    def measure(self, arm_model: ArmModel, q: torch.Tensor) -> ArmDistances:
        """The spheres' distances at configurations q (B, n), without autograd.

        The spheres that may come within the horizon (`arm_kernel.near_spheres` on the
        obstacles' `DistanceBound`; most spheres are far) get the exact distance to the
        nearest cloud point (KD-tree) and to the nearest box.
        """
        B, S = q.shape[0], len(self.spheres)
        d = np.full(B * S, self.horizon)  # flat (B·S,): one index per sphere, b·S + k
        point, box = np.full(B * S, -1), np.full(B * S, -1)
        R, t = ik_dls.link_frames(arm_model.chain, q)
        bound = self.bound
        b, k, centres = arm_kernel.near_spheres(
            R, t, self._kernel_spheres,
            bound.lower, bound.origin, bound.cell, bound.outside, self.horizon,
        )  # fmt: skip
        if len(b):
            radii = self._kernel_spheres[2][k]
            to_cloud, nearest = np.full(len(b), np.inf), np.full(len(b), -1)
            if self.tree is not None:
                reach = self.horizon + float(radii.max())
                to_cloud, nearest = self.tree.query(centres, k=1, distance_upper_bound=reach)
            to_box, which = arm_kernel.box_gaps(
                centres, self.T_base_boxes[:, :3, :3].numpy(),
                self.T_base_boxes[:, :3, 3].numpy(), self.box_halves.numpy(),
            )  # fmt: skip
            gap = np.minimum(to_cloud, to_box) - radii
            near = gap < self.horizon
            on_box = to_box[near] < to_cloud[near]
            index = b[near] * S + k[near]
            d[index] = gap[near]
            point[index] = np.where(on_box, -1, nearest[near])
            box[index] = np.where(on_box, which[near], -1)
        shaped = (torch.from_numpy(a.reshape(B, S)) for a in (d, point, box))
        return ArmDistances(*shaped)

    def differentiable(
        self,
        arm_model: ArmModel,
        q: torch.Tensor,
        measured: ArmDistances,
        least: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """(B, S) the measured distances, differentiable in q (B, n) for the spheres that matter
        to the smooth minimum: within KEEP·τ of their row's least, or of `least` (B, 1) where
        the minimum runs over several rows (the others weigh less than e^-KEEP of it; -inf:
        none of the row matters), and short of the horizon. The nearest points and boxes are
        held fixed."""
        if not (torch.is_grad_enabled() and q.requires_grad):
            return measured.d
        d = measured.d
        row_min = d.min(1, keepdim=True).values if least is None else least
        active = (d < self.horizon) & (d <= row_min + KEEP * self.smoothing)
        b, k = torch.nonzero(active, as_tuple=True)
        if len(b) == 0:
            return d + 0 * q.sum()
        rows, config = torch.unique(b, return_inverse=True)
        R, t = kinematics.link_frames(arm_model.chain, q[rows])  # (M, n, 3, 3), (M, n, 3)
        s = self.spheres
        link = s.link[k]
        centres = _place(R[config, link], t[config, link], s.centres[k])  # (N, 3)
        point, box = measured.point[b, k], measured.box[b, k]
        on_box = box >= 0
        if len(self.points):
            to_point = (centres - self.points[point.clamp_min(0)]).norm(dim=-1).clamp_min(1e-9)
        else:  # no cloud: every measured distance is to a box
            to_point = torch.full_like(centres[:, 0], torch.inf)
        gap = to_point
        if bool(on_box.any()):
            j = box.clamp_min(0)
            R_box, t_box = self.T_base_boxes[j, :3, :3], self.T_base_boxes[j, :3, 3]
            local = ((centres - t_box)[:, :, None] * R_box).sum(1)  # (N, 3): Rᵀ (c - t)
            halves = self.box_halves[j]
            to_box = box_signed_distance(local.unbind(1), halves.unbind(1))
            gap = torch.where(on_box, to_box, to_point)
        exact = (gap - s.radii[k]).clamp_max(self.horizon)
        return d.index_put((b, k), exact)

    def smooth_min(self, d: torch.Tensor) -> torch.Tensor:
        """-τ log Σ exp(-d/τ) over the last axis (B, K) and one term at the horizon (B,)."""
        tau = self.smoothing
        horizon = torch.full_like(d[:, :1], self.horizon)
        return -tau * torch.logsumexp(-torch.cat((d, horizon), 1) / tau, dim=1)


def for_context(context: Context, horizon: float, smoothing: float) -> ArmClearance:
    """The obstacles in the base frame, once per context, horizon and smoothing: the
    environment cloud with points on the scene's meshes (`MESH_SPACING` apart) and its
    KD-tree, and the scene's boxes, whose distances are exact."""
    key = (
        context.environment_points,
        context.scene,
        context.T_world_base.tobytes(),
        context.robot,
    )
    cached: dict = context.cache.setdefault(CACHE_KEY, {})
    entry = cached.get((horizon, smoothing))
    if (
        entry is not None
        and all(a is b for a, b in zip(entry[0][:2], key[:2], strict=True))
        and entry[0][2:] == key[2:]
    ):
        return entry[1]
    parts = [p for p in (context.environment_points,) if p is not None]
    for mesh in context.scene.meshes:
        on_faces = mesh_points(mesh.vertices, mesh.faces, MESH_SPACING)
        parts.append(on_faces[voxel_keep(on_faces, MESH_SPACING)])
    points = np.concatenate(parts) if parts else np.zeros((0, 3))
    T_base_world = se3.inverse(torch.as_tensor(context.T_world_base))
    points_base = points @ T_base_world[:3, :3].numpy().T + T_base_world[:3, 3].numpy()
    boxes = context.scene.boxes
    T_base_boxes = (
        T_base_world @ torch.from_numpy(np.stack([b.T_world_box for b in boxes])) if boxes else None
    )
    halves = torch.from_numpy(np.stack([b.half_extents for b in boxes])) if boxes else None
    if T_base_boxes is not None and halves is not None and len(points_base):
        # points the exact boxes account for are not needed twice
        gap = to_boxes(torch.from_numpy(points_base), T_base_boxes, halves)
        points_base = points_base[(gap >= ON_BOX).numpy()]
    spheres = robot_spheres.for_robot(context.robot_description)
    clearance = ArmClearance(points_base, horizon, smoothing, T_base_boxes, halves, spheres)
    if len(cached) >= 4:  # a few criteria share a context; drop the oldest horizon
        cached.pop(next(iter(cached)))
    cached[(horizon, smoothing)] = (key, clearance)
    return clearance
