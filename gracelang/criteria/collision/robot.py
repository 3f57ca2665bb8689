"""`collision.robot`: the whole arm's clearance at the configurations the executor will use.

`collision.boxes` sees the hand; the links behind it (a forearm inside a shelf board) are what a
real arm hits on the way in. This criterion places the spheres of `arm_spheres` at the IK
solutions of the grasp and the pre-grasp, which `execution.arm` solves once per batch for this
criterion and `execution.reach` alike, and measures their distance to the environment cloud.

Each batch is measured once without autograd (`ArmClearance.measure`: a distance-bound grid
culls the far spheres in a compiled kernel, a KD-tree and the exact boxes give the rest), the
free-arm search measures its candidates the same way, and only the spheres that matter to the
smooth minimum are then differentiated (`ArmClearance.differentiable`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.collision import arm_clearance
from gracelang.criteria.collision.arm_clearance import (
    ArmClearance,
    ArmClearanceCriterion,
    ArmDistances,
    to_boxes,
)
from gracelang.criteria.execution import free_arm
from gracelang.criteria.execution.arm import PoseSolution
from gracelang.criteria.execution.robot import ArmModel
from gracelang.criteria.registry import register
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context


SATURATION = 20.0  # logit at which the horizon sits (as `collision.boxes`)
__all__ = ["ArmClearance", "ArmDistances", "RobotCollision", "to_boxes"]


@register("collision.robot")
class RobotCollision(ArmClearanceCriterion):
    """Arm clearance: p = σ(C (d_min - clearance)), d_min over the links at both configurations.

    d_min is a smooth minimum (temperature `smoothing`, a lower bound of the hard minimum) of
    the signed distances from the spheres enclosing the arm's links (`robot_spheres.for_robot`:
    the Panda's ship, another arm's are fitted to its collision meshes once) to the nearest
    environment point, or to the context's scene geometry where it has some (boxes exactly,
    meshes by points on their faces), at the IK solutions of the grasp and of the
    pre-grasp (`pregrasp` back along the approach). With `free_arm`, a pose whose arm is not
    clear is solved again (`execution.free_arm`: the self-motion and restarts) and the clearest
    converged solution kept: a 7-DoF arm often has a free elbow for the same hand pose, and
    every arm has other branches.
    Gradient: through the spheres' forward kinematics and the implicit IK solution q*(g)
    (`execution.arm`), nearest points held fixed, for the spheres within KEEP·τ of their
    configuration's least distance (the others weigh less than e^-KEEP in the minimum).
    An empty cloud means nothing to hit: d_min is the horizon.
    """

    params = builtin_params("collision.robot")
    saturation = SATURATION

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d_min (B,) [m], differentiable w.r.t. the grasps."""
        require_grasps(T_world_grasp, self.name)
        arm_model, solution = self.solve(T_world_grasp, context)
        s = self.settings
        clearance = self._clearance(context)
        B = len(T_world_grasp)
        poses = solution.poses()
        q_all = torch.cat([pose.q_star for pose in poses])  # both poses in one pass
        measured = clearance.measure(arm_model, q_all)
        if s["free_arm"]:
            freed = [
                self._freed(arm_model, pose, part, clearance, context)
                for pose, part in zip(poses, measured.split(B), strict=True)
            ]
            poses = tuple(pose for pose, _ in freed)
            measured = ArmDistances.cat([m for _, m in freed])
            q_all = torch.cat([pose.q_star for pose in poses])
        d = clearance.differentiable(arm_model, q_all, measured)
        return clearance.smooth_min(torch.cat(d.split(B), 1))

    def pregrasp_configurations(
        self, T_world_grasp: torch.Tensor, context: Context
    ) -> np.ndarray | None:
        """(B, n) [rad] the pre-grasp configurations this criterion judged (the free arm where
        it found one), for an executor to start from; None without a pre-grasp."""
        with torch.no_grad():
            arm_model, solution = self.solve(T_world_grasp, context)
            s = self.settings
            pose = solution.pregrasp
            if pose is None:
                return None
            if s["free_arm"]:
                clearance = self._clearance(context)
                measured = clearance.measure(arm_model, pose.q_star)
                pose = self._freed(arm_model, pose, measured, clearance, context)[0]
            return pose.result.q.numpy()

    def _freed(
        self,
        arm_model: ArmModel,
        pose: PoseSolution,
        measured: ArmDistances,
        clearance: ArmClearance,
        context: Context,
    ) -> tuple[PoseSolution, ArmDistances]:
        """`pose` with its arm freed where it can be (`execution.free_arm`), and the spheres'
        distances there: `measured` (at `pose`) where it kept its solution."""

        candidates: list[ArmDistances] = []  # what `search` measured, to keep the chosen

        def clear_of(q: torch.Tensor) -> torch.Tensor:
            candidates.append(clearance.measure(arm_model, q))
            return clearance.smooth_min(candidates[-1].d)

        freed, changed, picked = free_arm.search(
            arm_model,
            pose,
            clearance.smooth_min(measured.d),
            clear_of,
            float(self.settings["clearance"]),
            context.cache,
        )
        if changed.numel():
            chosen = ArmDistances(*(a[picked] for a in candidates[-1].columns()))
            measured = measured.with_rows(changed, chosen)
        return freed, measured

    def _clearance(self, context: Context) -> ArmClearance:
        """The context's obstacles for this criterion's horizon (`arm_clearance.for_context`)."""
        return arm_clearance.for_context(context, self.horizon, float(self.settings["smoothing"]))
