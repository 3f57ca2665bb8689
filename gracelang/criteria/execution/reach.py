"""`execution.reach`: IK for the grasp and the pre-grasp, and manipulability there."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.execution import ik, kinematics
from gracelang.criteria.execution.arm import PoseSolution, hand_targets, residual, solve_arm
from gracelang.criteria.execution.robot import arm_for
from gracelang.criteria.execution.warm_start import store_for
from gracelang.criteria.hand import pregrasp_distance
from gracelang.criteria.logit_ops import logit_and
from gracelang.criteria.registry import register
from gracelang.geometry import se3
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context


@register("execution.reach")
class ReachCriterion(Criterion):
    """Reachability: p = σ(-C d) if IK fails (d ≥ ik_tolerance), else σ(C (ω - ω_min)).

    d is the SE(3) distance (‖Δt‖ + w·∠ΔR, the paper's ref. [32]) between the target and FK of
    the IK solution q*, ω = sqrt(det(J Jᵀ)) the manipulability at q*. The target is the gripper's
    base at T_base_world · T_world_grasp · T_grasp_base (the robot description's mount and
    grasp frame; for the Panda `panda_hand`, T_grasp_base = Rz(-π/2)). The pre-grasp
    (`pregrasp` back along -z of the grasp frame) must pass the same test; the two
    probabilities multiply (a conjunction).

    Gradient: q*(g) is differentiated as an implicit function, dq* = J⁺ dξ with dξ the body-frame
    change of the target, implemented as one autograd-visible Newton step
    q* + J⁺ log(FK(q*)⁻¹ T*) whose value is q* (to the IK residual) and whose derivative is J⁺.
    The pre-grasp solution, found from the grasp's, also follows the grasp solution's motion in
    the self-motion null space (I - J⁺J). ω(q) is differentiated by autograd through the torch
    kinematics. On the IK-failure branch, d is differentiated with q* held fixed (q* minimises
    the error locally, envelope theorem), which points the grasp back towards the workspace.
    """

    params = builtin_params("execution.reach")

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        require_grasps(T_world_grasp, self.name)
        arm = solve_arm(
            arm_for(context.robot, self.name),
            T_world_grasp,
            context,
            pregrasp_distance(self.settings["pregrasp"], context),
            str(self.settings["solver"]),
        )
        logit = self._pose_logit(arm.grasp)
        if arm.pregrasp is not None:
            logit = logit_and(logit, self._pose_logit(arm.pregrasp))
        return logit

    def _pose_logit(self, pose: PoseSolution) -> torch.Tensor:
        """Logits (B,) of one pose from its shared solution (`execution.arm`).

        The residual ξ of the solution is exact for the angle ‖ω‖ at any ξ (ωᵀ Jr⁻¹(ω) = ωᵀ).
        ω(q*) is taken to first order about q, ω(q) + ∇ω(q)·(q* - q), with ∇ω from the compiled
        kernel.
        """
        s = self.settings
        xi = residual(pose.result, pose.T_base_target)  # (B, 6), ≈ 0 when reached
        offset = pose.T_base_target[:, :3, 3] - pose.terms.T_base_frame[:, :3, 3]  # (B, 3) [m]
        # the SE(3) distance ‖Δt‖ + w ∠ΔR of se3.distance, ∠ΔR = ‖ω‖ of the residual
        d = offset.norm(dim=-1) + s["rotation_weight"] * xi[:, 3:].norm(dim=-1)
        omega = pose.terms.omega + (pose.terms.grad_omega * (pose.q_star - pose.result.q)).sum(-1)
        reached = d.detach() < s["ik_tolerance"]
        C = s["sharpness"]
        return torch.where(reached, C * (omega - s["omega_min"]), -C * d)

    def solve(self, T_world_grasp: torch.Tensor, context: Context) -> dict[str, torch.Tensor]:
        """Diagnostics without gradients: q, d, ω for the grasp (and the pre-grasp if any)."""
        require_grasps(T_world_grasp, self.name)
        arm_model = arm_for(context.robot, self.name)
        with torch.no_grad():
            T_base_hand, T_base_pre = hand_targets(
                arm_model,
                T_world_grasp,
                context,
                pregrasp_distance(self.settings["pregrasp"], context),
            )
            out: dict[str, torch.Tensor] = {}
            targets = {"grasp": T_base_hand}
            if T_base_pre is not None:
                targets["pregrasp"] = T_base_pre
            store = store_for(context.cache, arm_model.chain.dof)
            q0, _ = store.seeds(targets["grasp"], arm_model.q_ready)
            for name, T in targets.items():
                result = ik.solve(arm_model, T, q0, self.settings["solver"])
                T_sol, J = kinematics.fk_and_local_jacobian(arm_model.chain, result.q)
                out[f"{name}_q"] = result.q
                out[f"{name}_distance"] = se3.distance(T_sol, T, self.settings["rotation_weight"])
                out[f"{name}_omega"] = kinematics.manipulability(J)
                q0 = result.q
            return out
