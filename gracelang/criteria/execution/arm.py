"""The arm's IK solutions at a batch of grasps (grasp and pre-grasp), solved once per batch and
shared by the criteria that look at the arm there (`execution.reach`, `collision.robot`).

Each pose's solution q* is made differentiable as an implicit function of the grasp: one
autograd-visible Newton step q + J⁺ ξ whose value is q (to the IK residual) and whose derivative
is J⁺ (see `execution.reach`). The pre-grasp's solution, seeded from the grasp's, also follows
the grasp solution's motion within the self-motion null space (I - J⁺J).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import TYPE_CHECKING

import torch

from gracelang.criteria.execution import ik, ik_dls
from gracelang.criteria.execution.ik_dls import IKResult, PoseTerms
from gracelang.criteria.execution.robot import ArmModel
from gracelang.criteria.execution.warm_start import store_for
from gracelang.geometry import se3

if TYPE_CHECKING:
    from gracelang.context import Context

PSEUDO_INVERSE_DAMPING = 1e-6  # λ of J⁺ in the implicit-function gradient
CACHE_KEY = "execution/arm-solution"
_LOCK = threading.Lock()  # the two criterion lanes may ask for the same batch at once


@dataclass(frozen=True)
class PoseSolution:
    """IK at one pose per grasp: the solver's result, the kernel's terms there, the target and
    the differentiable solution."""

    result: IKResult  # q (B, n) and body error (B, 6), no autograd
    terms: PoseTerms
    T_base_target: torch.Tensor  # (B, 4, 4) gripper-base target, differentiable in the grasp
    q_star: torch.Tensor  # (B, n) [rad], value result.q, derivative J⁺ dξ (+ null-space motion)

    @property
    def converged(self) -> torch.Tensor:
        return ik.converged(self.result)


@dataclass(frozen=True)
class ArmSolution:
    grasp: PoseSolution
    pregrasp: PoseSolution | None  # None when the pre-grasp distance is 0

    def poses(self) -> tuple[PoseSolution, ...]:
        return (self.grasp,) if self.pregrasp is None else (self.grasp, self.pregrasp)


def body_motion(T: torch.Tensor) -> torch.Tensor:
    """(B, 6) twist δ = (v, ω) of T (B, 4, 4) in its own frame, zero-valued: T⁻¹ dT = [δ]^."""
    M = se3.inverse(T.detach()) @ T
    omega = 0.5 * torch.stack(
        (M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]), -1
    )
    twist = torch.cat((M[:, :3, 3], omega), -1)
    return twist - twist.detach()


def translation_z(offset: float) -> torch.Tensor:
    T = torch.eye(4, dtype=torch.float64)
    T[2, 3] = offset
    return T


def residual(solution: IKResult, T_base_target: torch.Tensor) -> torch.Tensor:
    """(B, 6) ξ = log(FK(q)⁻¹ T*): the solver's final error plus the target's body-frame motion
    δ (log(Exp(ξ) Exp(δ)) = ξ + Jr⁻¹(ξ) δ with Jr⁻¹ ≈ I, exact at a converged solution)."""
    return solution.error + body_motion(T_base_target)


def implicit_solution(
    result: IKResult,
    terms: PoseTerms,
    T_base_target: torch.Tensor,
    q_seed: torch.Tensor | None = None,
) -> torch.Tensor:
    """q* (B, n): value q, derivative J⁺ dξ, plus the seed's motion in the null space when the
    solver started from a differentiable `q_seed` (it ends near the solution nearest its seed)."""
    xi = residual(result, T_base_target)
    q_star = result.q + (terms.pinv @ xi[:, :, None])[:, :, 0]
    if q_seed is not None:
        motion = (q_seed - q_seed.detach())[:, :, None]
        q_star = q_star + (terms.null_space() @ motion)[:, :, 0]
    return q_star


def solve_pose(
    arm_model: ArmModel,
    T_base_target: torch.Tensor,
    seeds: torch.Tensor,
    solver: str,
    no_retry: torch.Tensor | None = None,
    q_seed: torch.Tensor | None = None,
) -> PoseSolution:
    """IK (restarts for failures outside `no_retry`), the kernel's terms and the differentiable
    solution at targets (B, 4, 4) from `seeds` (B, n)."""
    with torch.no_grad():
        result = ik.solve(arm_model, T_base_target.detach(), seeds, solver, no_retry=no_retry)
    terms = ik_dls.pose_terms(arm_model.chain, result.q, PSEUDO_INVERSE_DAMPING)
    q_star = implicit_solution(result, terms, T_base_target, q_seed)
    return PoseSolution(result, terms, T_base_target, q_star)


def hand_targets(
    arm_model: ArmModel, T_world_grasp: torch.Tensor, context: Context, pregrasp: float
) -> tuple[torch.Tensor, torch.Tensor | None]:
    """Gripper-base targets (B, 4, 4) in the arm's base frame at the grasp and the pre-grasp
    (None if `pregrasp` is 0), `pregrasp` [m] back along the grasp frame's -z."""
    T_base_world = se3.inverse(torch.as_tensor(context.T_world_base, dtype=torch.float64))
    T_hand = arm_model.T_grasp_base
    T_base_grasp = T_base_world @ T_world_grasp
    pre = T_base_grasp @ translation_z(-pregrasp) @ T_hand if pregrasp > 0 else None
    return T_base_grasp @ T_hand, pre


def solve_arm(
    arm_model: ArmModel, T_world_grasp: torch.Tensor, context: Context, pregrasp: float, solver: str
) -> ArmSolution:
    """The arm's solutions at the grasps (B, 4, 4) and their pre-grasps, once per batch.

    The last batch's solution is kept in `context.cache`: a second criterion asking for the same
    tensor (same object, unmodified) with the same pre-grasp and solver gets it without solving.
    """
    key = (pregrasp, solver, torch.is_grad_enabled())
    with _LOCK:
        cached = context.cache.get(CACHE_KEY)
        if (
            cached is not None
            and cached[0] is T_world_grasp
            and cached[1] == (key, T_world_grasp._version)
        ):
            return cached[2]
        solution = _solve_arm(arm_model, T_world_grasp, context, pregrasp, solver)
        context.cache[CACHE_KEY] = (T_world_grasp, (key, T_world_grasp._version), solution)
        return solution


def _solve_arm(
    arm_model: ArmModel, T_world_grasp: torch.Tensor, context: Context, pregrasp: float, solver: str
) -> ArmSolution:
    T_base_hand, T_base_pre = hand_targets(arm_model, T_world_grasp, context, pregrasp)
    store = store_for(context.cache, arm_model.chain.dof)
    with torch.no_grad():
        seeds, hard = store.seeds(T_base_hand, arm_model.q_ready)
    grasp = solve_pose(arm_model, T_base_hand, seeds, solver, no_retry=hard)
    store.add(T_base_hand, grasp.result.q, grasp.converged)
    if T_base_pre is None:
        return ArmSolution(grasp, None)
    # seeded one Newton step from the grasp: the pre-grasp is a pure -z motion of the hand
    back = torch.tensor([0.0, 0.0, -pregrasp, 0.0, 0.0, 0.0], dtype=torch.float64)
    seeds = grasp.result.q + grasp.terms.pinv @ back
    # a pre-grasp whose grasp failed is not worth restarts
    pre = solve_pose(
        arm_model, T_base_pre, seeds, solver, no_retry=~grasp.converged, q_seed=grasp.q_star
    )
    return ArmSolution(grasp, pre)
