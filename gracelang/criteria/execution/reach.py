"""`execution.reach`: IK for the grasp and the pre-grasp, and manipulability there."""

from __future__ import annotations

from typing import TYPE_CHECKING

import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.execution import ik, ik_dls, kinematics
from gracelang.criteria.execution.ik_dls import IKResult
from gracelang.criteria.execution.robot import PandaModel, load_panda
from gracelang.criteria.execution.warm_start import store_for
from gracelang.criteria.logit_ops import logit_and
from gracelang.criteria.registry import register
from gracelang.errors import BackendUnavailableError
from gracelang.geometry import se3
from gracelang.geometry.gripper import T_GRASP_PANDA_HAND
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

PSEUDO_INVERSE_DAMPING = 1e-6  # λ of J⁺ in the implicit-function gradient


def _body_motion(T: torch.Tensor) -> torch.Tensor:
    """(B, 6) twist δ = (v, ω) of T (B, 4, 4) in its own frame, zero-valued: T⁻¹ dT = [δ]^."""
    M = se3.inverse(T.detach()) @ T
    omega = 0.5 * torch.stack(
        (M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]), -1
    )
    twist = torch.cat((M[:, :3, 3], omega), -1)
    return twist - twist.detach()


def _translation_z(offset: float) -> torch.Tensor:
    T = torch.eye(4, dtype=torch.float64)
    T[2, 3] = offset
    return T


@register("execution.reach")
class ReachCriterion(Criterion):
    """Reachability: p = σ(-C d) if IK fails (d ≥ ik_tolerance), else σ(C (ω - ω_min)).

    d is the SE(3) distance (‖Δt‖ + w·∠ΔR, the paper's ref. [32]) between the target and FK of
    the IK solution q*, ω = sqrt(det(J Jᵀ)) the manipulability at q*. The target is `panda_hand`
    at T_base_world · T_world_grasp · Rz(-π/2). The pre-grasp (`pregrasp` back along -z of the
    grasp frame) must pass the same test; the two probabilities multiply (a conjunction).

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
        panda = self._robot(context)
        T_base_world = se3.inverse(torch.as_tensor(context.T_world_base, dtype=torch.float64))
        T_hand = torch.from_numpy(T_GRASP_PANDA_HAND)
        T_base_grasp = T_base_world @ T_world_grasp
        T_base_hand = T_base_grasp @ T_hand  # (B, 4, 4)
        store = store_for(context.cache, panda.chain.dof)
        with torch.no_grad():
            seeds, hard = store.seeds(T_base_hand, panda.q_ready)
            solver = self.settings["solver"]
            grasp = ik.solve(panda, T_base_hand.detach(), seeds, solver, no_retry=hard)
            store.add(T_base_hand, grasp.q, ik.converged(grasp))
        terms = ik_dls.pose_terms(panda.chain, grasp.q, PSEUDO_INVERSE_DAMPING)
        logit, q_grasp = self._pose_logit(grasp, terms, T_base_hand)
        offset = float(self.settings["pregrasp"])
        if offset > 0:
            T_base_pre = T_base_grasp @ _translation_z(-offset) @ T_hand
            # seeded one Newton step from the grasp: the pre-grasp is a pure -z motion of the hand
            back = torch.tensor([0.0, 0.0, -offset, 0.0, 0.0, 0.0], dtype=torch.float64)
            seeds = grasp.q + terms.pinv @ back
            with torch.no_grad():  # a pre-grasp whose grasp failed is not worth restarts
                pre = ik.solve(
                    panda, T_base_pre.detach(), seeds, solver, no_retry=~ik.converged(grasp)
                )
            pre_terms = ik_dls.pose_terms(panda.chain, pre.q, PSEUDO_INVERSE_DAMPING)
            logit_pre, _ = self._pose_logit(pre, pre_terms, T_base_pre, q_grasp)
            logit = logit_and(logit, logit_pre)
        return logit

    def _robot(self, context: Context) -> PandaModel:
        if context.robot != "panda":
            raise BackendUnavailableError(
                self.name,
                f"no kinematic model for robot {context.robot!r}",
                "the built-in model is 'panda' (example-robot-data)",
            )
        return load_panda()

    def _pose_logit(
        self,
        solution: IKResult,
        terms: ik_dls.PoseTerms,
        T_base_target: torch.Tensor,
        q_seed: torch.Tensor | None = None,
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """(logits (B,), differentiable q* (B, n)) of one pose from its IK solution and the
        kernel's `terms` there.

        The residual ξ = log(FK(q)⁻¹ T*) is the solver's final error plus the target's body-frame
        motion δ: log(Exp(ξ) Exp(δ)) = ξ + Jr⁻¹(ξ) δ with Jr⁻¹ ≈ I, exact at a converged
        solution, and exact for the angle ‖ω‖ at any ξ (ωᵀ Jr⁻¹(ω) = ωᵀ). `q_seed` is the
        differentiable solution the IK started from (the grasp's, for the pre-grasp): the solver
        ends near the solution closest to its seed, so q* also follows the seed's motion within
        the self-motion null space N = I - J⁺J. ω(q*) is taken to first order about q,
        ω(q) + ∇ω(q)·(q* - q), with ∇ω from the compiled kernel.
        """
        s = self.settings
        q = solution.q
        residual = solution.error + _body_motion(T_base_target)  # (B, 6), ≈ 0 when reached
        t_solution = terms.T_base_frame[:, :3, 3]
        offset = T_base_target[:, :3, 3] - t_solution  # (B, 3) [m]
        # the SE(3) distance ‖Δt‖ + w ∠ΔR of se3.distance, ∠ΔR = ‖ω‖ of the residual
        d = offset.norm(dim=-1) + s["rotation_weight"] * residual[:, 3:].norm(dim=-1)
        q_star = q + (terms.pinv @ residual[:, :, None])[:, :, 0]
        if q_seed is not None:
            motion = (q_seed - q_seed.detach())[:, :, None]
            q_star = q_star + (terms.null_space() @ motion)[:, :, 0]
        omega = terms.omega + (terms.grad_omega * (q_star - q)).sum(-1)
        reached = d.detach() < s["ik_tolerance"]
        C = s["sharpness"]
        return torch.where(reached, C * (omega - s["omega_min"]), -C * d), q_star

    def solve(self, T_world_grasp: torch.Tensor, context: Context) -> dict[str, torch.Tensor]:
        """Diagnostics without gradients: q, d, ω for the grasp (and the pre-grasp if any)."""
        require_grasps(T_world_grasp, self.name)
        panda = self._robot(context)
        with torch.no_grad():
            T_base_world = se3.inverse(torch.as_tensor(context.T_world_base, dtype=torch.float64))
            T_base_grasp = T_base_world @ T_world_grasp
            T_hand = torch.from_numpy(T_GRASP_PANDA_HAND)
            out: dict[str, torch.Tensor] = {}
            targets = {"grasp": T_base_grasp @ T_hand}
            if self.settings["pregrasp"] > 0:
                offset = _translation_z(-float(self.settings["pregrasp"]))
                targets["pregrasp"] = T_base_grasp @ offset @ T_hand
            q0, _ = store_for(context.cache, panda.chain.dof).seeds(targets["grasp"], panda.q_ready)
            for name, T in targets.items():
                result = ik.solve(panda, T, q0, self.settings["solver"])
                T_sol, J = kinematics.fk_and_local_jacobian(panda.chain, result.q)
                out[f"{name}_q"] = result.q
                out[f"{name}_distance"] = se3.distance(T_sol, T, self.settings["rotation_weight"])
                out[f"{name}_omega"] = kinematics.manipulability(J)
                q0 = result.q
            return out
