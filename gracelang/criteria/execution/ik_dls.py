"""Batched damped-least-squares IK with joint limits, vectorised over the batch in torch.

Each iteration solves, for every still-unconverged configuration at once,
`dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e` with e = log(T(q)⁻¹ T*) the body-frame pose error and J the LOCAL
frame Jacobian, then clamps q to the joint limits (projected DLS). Converged rows drop out of the
working set, so a warm-started batch costs only the few iterations its slowest rows need.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.robot import SerialChain
from gracelang.geometry import se3


@dataclass(frozen=True)
class IKOptions:
    """Stopping and step rules of the DLS iteration."""

    max_iterations: int = 60
    tolerance: float = 1e-6  # ‖e‖ (m and rad mixed) at which a row stops
    damping: float = 1e-3  # λ
    max_step: float = 0.4  # [rad] largest joint step per iteration (∞-norm)
    adaptive_damping: float = 0.01  # β in λ² = damping² + β‖e‖²
    patience: int = 4  # iterations a row may go without improving its error by `progress`
    progress: float = 0.05  # relative decrease of ‖e‖ that counts as improving


@dataclass(frozen=True)
class IKResult:
    """Solutions q (B, n) [rad], final body errors (B, 6), iterations used by each row (B,)."""

    q: torch.Tensor
    error: torch.Tensor
    iterations: torch.Tensor


def pose_error(T_current: torch.Tensor, T_target: torch.Tensor) -> torch.Tensor:
    """Body-frame error (B, 6) = log(T_current⁻¹ T_target)."""
    return se3.log(se3.inverse(T_current) @ T_target)


def dls_step(
    J: torch.Tensor, e: torch.Tensor, damping: float, adaptive: float = 0.0
) -> torch.Tensor:
    """dq (B, n) = Jᵀ (J Jᵀ + λ² I)⁻¹ e for J (B, 6, n) and e (B, 6).

    λ² = damping² + adaptive·‖e‖²: far from the target (or when it is out of reach) the step is
    damped more, which keeps the iteration from oscillating at the edge of the workspace; near
    convergence it is plain DLS with a tiny λ, hence Newton-fast.
    """
    lam2 = damping**2 + adaptive * (e * e).sum(-1)  # (B,)
    A = J @ J.transpose(1, 2)
    A = A + lam2[:, None, None] * torch.eye(6, dtype=J.dtype)
    return (J.transpose(1, 2) @ torch.linalg.solve(A, e[:, :, None]))[:, :, 0]


@torch.no_grad()
def solve(
    chain: SerialChain,
    T_base_target: torch.Tensor,
    q0: torch.Tensor,
    options: IKOptions = IKOptions(),
) -> IKResult:
    """IK for targets (B, 4, 4) in the base frame from initial guesses q0 (B, n)."""
    lower, upper = chain.lower.to(q0.dtype), chain.upper.to(q0.dtype)
    q = torch.minimum(torch.maximum(q0.clone(), lower), upper)
    B = q.shape[0]
    error = torch.zeros(B, 6, dtype=q.dtype)
    iterations = torch.zeros(B, dtype=torch.int64)
    active = torch.arange(B)
    best = torch.full((B,), float("inf"), dtype=q.dtype)  # best ‖e‖ of each row so far
    stalled = torch.zeros(B, dtype=torch.int64)  # iterations since it last improved enough
    for it in range(options.max_iterations + 1):
        T, J = kinematics.fk_and_local_jacobian(chain, q[active])
        e = pose_error(T, T_base_target[active])
        error[active] = e
        norm = e.norm(dim=-1)
        improved = norm < (1 - options.progress) * best[active]
        best[active] = torch.minimum(best[active], norm)
        stalled[active] = torch.where(improved, 0, stalled[active] + 1)
        # rows that converged, or stopped improving (out of reach, at a joint limit), drop out
        done = (norm < options.tolerance) | (stalled[active] > options.patience)
        iterations[active[done]] = it
        if it == options.max_iterations:
            iterations[active[~done]] = it
            break
        keep = ~done
        active, J, e = active[keep], J[keep], e[keep]
        if active.numel() == 0:
            break
        dq = dls_step(J, e, options.damping, options.adaptive_damping)
        scale = (options.max_step / dq.abs().amax(-1, keepdim=True).clamp(min=1e-12)).clamp(max=1)
        q[active] = torch.minimum(torch.maximum(q[active] + scale * dq, lower), upper)
    return IKResult(q, error, iterations)
