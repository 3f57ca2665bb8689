"""`collision.robot`: the whole arm's clearance at the configurations the executor will use.

`collision.boxes` sees the hand; the links behind it (a forearm inside a shelf board) are what a
real arm hits on the way in. This criterion places the spheres of `arm_spheres` at the IK
solutions of the grasp and the pre-grasp, which `execution.arm` solves once per batch for this
criterion and `execution.reach` alike, and measures their distance to the environment cloud.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch
from scipy.spatial import cKDTree

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.collision import arm_spheres
from gracelang.criteria.execution import arm, free_arm, kinematics
from gracelang.criteria.execution.arm import PoseSolution
from gracelang.criteria.execution.robot import PandaModel, panda_for
from gracelang.criteria.registry import register
from gracelang.geometry import se3
from gracelang.geometry.box_distance import box_signed_distance
from gracelang.geometry.clouds import mesh_points, voxel_cover, voxel_keep
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context


def _place(R: torch.Tensor, t: torch.Tensor, local: torch.Tensor) -> torch.Tensor:
    """Points (..., K, 3) of link frames (..., K, 3, 3), (..., K, 3): R p + t, written out (a
    batch of 3 × 3 products costs more as matmuls)."""
    return (R * local[..., None, :]).sum(-1) + t


MESH_SPACING = 0.005  # [m] between the points that stand for a scene mesh (the cloud's voxel)
ON_BOX = 0.002  # [m] cloud points this close to a scene box are left to the box's exact distance
COARSE_VOXEL = 0.02  # [m] voxel of the cover that culls far links and spheres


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


SATURATION = 20.0  # logit at which the horizon sits (as `collision.boxes`)
CACHE_KEY = "collision.robot/cloud"


class ArmClearance:
    """Distances from the arm's spheres to one environment cloud and the scene's exact boxes
    (K of them, none without scene geometry), in the robot's base frame."""

    def __init__(
        self,
        points_base: np.ndarray,
        horizon: float,
        smoothing: float,
        T_base_boxes: torch.Tensor | None = None,  # (K, 4, 4)
        box_halves: torch.Tensor | None = None,  # (K, 3) [m]
    ):
        self.T_base_boxes, self.box_halves = T_base_boxes, box_halves
        self.tree = cKDTree(points_base) if len(points_base) else None
        self.points = torch.from_numpy(points_base)
        coarse, self.cover = voxel_cover(points_base, COARSE_VOXEL)
        self.coarse = cKDTree(coarse) if len(coarse) else None
        self.horizon, self.smoothing = horizon, smoothing
        self.spheres = arm_spheres.load()

    def _near(self, centres: np.ndarray, radii: torch.Tensor) -> torch.Tensor:
        """(N,) True where a ball (centres (N, 3), radii (N,)) may come within the horizon of
        the cloud: tested on the coarse cover, whose distances less its radius are lower bounds
        (a cheap query: few points, so the search ends early)."""
        if len(centres) == 0 or self.coarse is None:
            return torch.zeros(len(centres), dtype=torch.bool)
        reach = self.horizon + self.cover
        bound = reach + float(radii.max())
        gap, _ = self.coarse.query(centres, k=1, distance_upper_bound=bound)
        return torch.from_numpy(gap) < reach + radii

    def sphere_distances(self, panda: PandaModel, q: torch.Tensor) -> torch.Tensor:
        """(B, S) [m] signed distance of each sphere to its nearest cloud point or scene box,
        capped at the horizon; differentiable in q (B, n) with the nearest points held fixed.

        Three stages: a ball around each half of a link's spheres, then the spheres of the
        halves whose ball may come within the horizon, both against the cloud's coarse cover;
        then the exact nearest point for the spheres still near (most spheres are not).
        """
        R, t = kinematics.link_frames(panda.chain, q)  # (B, n, 3, 3), (B, n, 3)
        s = self.spheres
        B, S = q.shape[0], len(s)
        far = torch.full((B, S), self.horizon, dtype=q.dtype)
        if self.tree is None or B == 0:
            return self._with_boxes(far + 0 * t.sum(), R, t)
        balls = _place(R[:, s.group_link], t[:, s.group_link], s.group_centres)  # (B, G, 3)
        balls_near = self._near(balls.detach().reshape(-1, 3).numpy(), s.group_radii.repeat(B))
        b, k = torch.nonzero(balls_near.reshape(B, -1)[:, s.group], as_tuple=True)
        centres = _place(R[b, s.link[k]], t[b, s.link[k]], s.centres[k])  # (N, 3)
        near = self._near(centres.detach().numpy(), s.radii[k])
        b, k, centres = b[near], k[near], centres[near]  # the near spheres only
        if len(b) == 0:
            return self._with_boxes(far + 0 * t.sum(), R, t)
        bound = self.horizon + float(s.radii.max())
        gap, index = self.tree.query(centres.detach().numpy(), k=1, distance_upper_bound=bound)
        found = torch.from_numpy(np.isfinite(gap))
        nearest = self.points[torch.from_numpy(np.where(np.isfinite(gap), index, 0))]
        d = (centres - nearest).norm(dim=-1).clamp_min(1e-9) - s.radii[k]
        d = torch.where(found, d.clamp_max(self.horizon), torch.full_like(d, self.horizon))
        return self._with_boxes(far.index_put((b, k), d), R, t)

    def _with_boxes(self, d: torch.Tensor, R: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        """d (B, S) lowered to each sphere's exact signed distance to the nearest scene box:
        the parts of shelves and tables that no camera saw are there too. Screened without
        autograd on half-link balls; only the spheres of balls within the horizon of a box are
        differentiated."""
        if self.T_base_boxes is None or self.box_halves is None or len(self.box_halves) == 0:
            return d
        s = self.spheres
        with torch.no_grad():  # the half-link balls, then every sphere of the near ones
            balls = _place(R[:, s.group_link], t[:, s.group_link], s.group_centres)  # (B, G, 3)
            near_group = self._to_boxes(balls) - s.group_radii < self.horizon
            b, k = torch.nonzero(near_group[:, s.group], as_tuple=True)
        if len(b) == 0:
            return d
        centres = _place(R[b, s.link[k]], t[b, s.link[k]], s.centres[k])  # (N, 3)
        gap = self._to_boxes(centres) - s.radii[k]
        return d.index_put((b, k), torch.minimum(d[b, k], gap))

    def _to_boxes(self, points: torch.Tensor) -> torch.Tensor:
        assert self.T_base_boxes is not None and self.box_halves is not None
        return to_boxes(points, self.T_base_boxes, self.box_halves)

    def smooth_min(self, d: torch.Tensor) -> torch.Tensor:
        """-τ log Σ exp(-d/τ) over the last axis (B, K) and one term at the horizon (B,)."""
        tau = self.smoothing
        horizon = torch.full_like(d[:, :1], self.horizon)
        return -tau * torch.logsumexp(-torch.cat((d, horizon), 1) / tau, dim=1)


@register("collision.robot")
class RobotCollision(Criterion):
    """Arm clearance: p = σ(C (d_min - clearance)), d_min over the links at both configurations.

    d_min is a smooth minimum (temperature `smoothing`, a lower bound of the hard minimum) of
    the signed distances from the spheres enclosing `panda_link1` .. `panda_link7` to the
    nearest environment point, or to the context's scene geometry where it has some (boxes
    exactly, meshes by points on their faces), at the IK solutions of the grasp and of the
    pre-grasp (`pregrasp` back along the approach). With `free_arm`, a pose whose arm is not
    clear is solved again (`execution.free_arm`: the self-motion and restarts) and the clearest
    converged solution kept: the 7-DoF arm often has a free elbow for the same hand pose.
    Gradient: through the spheres' forward kinematics and the implicit IK solution q*(g)
    (`execution.arm`), nearest points held fixed.
    An empty cloud means nothing to hit: d_min is the horizon.
    """

    params = builtin_params("collision.robot")

    @property
    def horizon(self) -> float:
        s = self.settings
        return float(s["clearance"] + SATURATION / s["sharpness"] + SATURATION * s["smoothing"])

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        return self.settings["sharpness"] * (
            self.distances(T_world_grasp, context) - self.settings["clearance"]
        )

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d_min (B,) [m], differentiable w.r.t. the grasps."""
        require_grasps(T_world_grasp, self.name)
        panda = panda_for(context.robot, self.name)
        s = self.settings
        solution = arm.solve_arm(
            panda, T_world_grasp, context, float(s["pregrasp"]), str(s["solver"])
        )
        clearance = self._clearance(context)
        poses = solution.poses()
        q_all = torch.cat([pose.q_star for pose in poses])  # both poses in one pass
        per_pose = list(clearance.sphere_distances(panda, q_all).split(len(T_world_grasp)))
        if s["free_arm"]:
            per_pose = [
                self._freed(panda, pose, d, clearance, context)[1]
                for pose, d in zip(poses, per_pose, strict=True)
            ]
        return clearance.smooth_min(torch.cat(per_pose, 1))

    def pregrasp_configurations(
        self, T_world_grasp: torch.Tensor, context: Context
    ) -> np.ndarray | None:
        """(B, n) [rad] the pre-grasp configurations this criterion judged (the free arm where
        it found one), for an executor to start from; None without a pre-grasp."""
        with torch.no_grad():
            panda = panda_for(context.robot, self.name)
            s = self.settings
            solution = arm.solve_arm(
                panda, T_world_grasp, context, float(s["pregrasp"]), str(s["solver"])
            )
            pose = solution.pregrasp
            if pose is None:
                return None
            if s["free_arm"]:
                clearance = self._clearance(context)
                d = clearance.sphere_distances(panda, pose.result.q)
                pose = self._freed(panda, pose, d, clearance, context)[0]
            return pose.result.q.numpy()

    def _freed(
        self,
        panda: PandaModel,
        pose: PoseSolution,
        d: torch.Tensor,
        clearance: ArmClearance,
        context: Context,
    ) -> tuple[PoseSolution, torch.Tensor]:
        """`pose` with its arm freed where it can be (`execution.free_arm`), and the sphere
        distances d (B, S) there: those of `pose` (given) where it kept its solution."""

        def clear_of(q: torch.Tensor) -> torch.Tensor:
            return clearance.smooth_min(clearance.sphere_distances(panda, q))

        freed, changed = free_arm.search(
            panda,
            pose,
            clearance.smooth_min(d.detach()),
            clear_of,
            float(self.settings["clearance"]),
            context.cache,
        )
        if changed.numel():
            d = d.index_put((changed,), clearance.sphere_distances(panda, freed.q_star[changed]))
        return freed, d

    def _clearance(self, context: Context) -> ArmClearance:
        """The obstacles in the base frame, once per context: the environment cloud with
        points on the scene's meshes (`MESH_SPACING` apart) and its KD-tree, and the scene's
        boxes, whose distances are exact."""
        key = (context.environment_points, context.scene, context.T_world_base.tobytes())
        cached = context.cache.get(CACHE_KEY)
        if (
            cached is not None
            and all(a is b for a, b in zip(cached[0][:2], key[:2], strict=True))
            and cached[0][2:] == (key[2], self.horizon)
        ):
            return cached[1]
        parts = [p for p in (context.environment_points,) if p is not None]
        for mesh in context.scene.meshes:
            on_faces = mesh_points(mesh.vertices, mesh.faces, MESH_SPACING)
            parts.append(on_faces[voxel_keep(on_faces, MESH_SPACING)])
        points = np.concatenate(parts) if parts else np.zeros((0, 3))
        T_base_world = se3.inverse(torch.as_tensor(context.T_world_base))
        points_base = points @ T_base_world[:3, :3].numpy().T + T_base_world[:3, 3].numpy()
        boxes = context.scene.boxes
        T_base_boxes = (
            T_base_world @ torch.from_numpy(np.stack([b.T_world_box for b in boxes]))
            if boxes
            else None
        )
        halves = torch.from_numpy(np.stack([b.half_extents for b in boxes])) if boxes else None
        if T_base_boxes is not None and halves is not None and len(points_base):
            # points the exact boxes account for are not needed twice
            gap = to_boxes(torch.from_numpy(points_base), T_base_boxes, halves)
            points_base = points_base[(gap >= ON_BOX).numpy()]
        smoothing = float(self.settings["smoothing"])
        clearance = ArmClearance(points_base, self.horizon, smoothing, T_base_boxes, halves)
        context.cache[CACHE_KEY] = ((*key, self.horizon), clearance)
        return clearance
