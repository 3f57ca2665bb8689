"""Damped-least-squares IK with joint limits for a batch of targets.

Each iteration solves `dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e` with e = log(T(q)⁻¹ T*) the body-frame pose
error and J the LOCAL frame Jacobian; joints that sit on a limit and would push past it are held
and the step is solved again without them (projected, active-set DLS), then q is clamped to the
limits. A row stops when it converges or stops improving; rows iterate independently in the
compiled `ik_kernel`, so a warm-started batch costs a few iterations per row, and a slow row
costs only its own iterations.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import torch

from gracelang.criteria.execution import ik_kernel
from gracelang.criteria.execution.chain import SerialChain
from gracelang.geometry import se3

LIMIT_MARGIN = 1e-9  # [rad] a joint this close to a limit counts as sitting on it
MANIPULABILITY_EPS = 1e-12  # ε of J Jᵀ + εI, as `kinematics.manipulability`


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


def solve(
    chain: SerialChain,
    T_base_target: torch.Tensor,
    q0: torch.Tensor,
    options: IKOptions = IKOptions(),
) -> IKResult:
    """IK for targets (B, 4, 4) in the base frame from initial guesses q0 (B, n).

    Each row iterates on its own in the compiled `ik_kernel`; inputs and results are torch.
    """
    T = np.ascontiguousarray(T_base_target.detach().numpy())
    lower, upper = chain.lower.numpy(), chain.upper.numpy()
    q = np.clip(q0.detach().numpy().astype(np.float64), lower, upper)
    error = np.zeros((len(q), 6))
    iterations = np.zeros(len(q), dtype=np.int64)
    settings = (
        float(options.max_iterations),
        options.tolerance,
        options.damping,
        options.max_step,
        options.adaptive_damping,
        float(options.patience),
        options.progress,
        LIMIT_MARGIN,
    )
    R_target = np.ascontiguousarray(T[:, :3, :3])
    t_target = np.ascontiguousarray(T[:, :3, 3])
    ik_kernel.solve_rows(
        _kernel_chain(chain), lower, upper, R_target, t_target, q, settings, error, iterations
    )
    return IKResult(torch.from_numpy(q), torch.from_numpy(error), torch.from_numpy(iterations))


def link_frames(chain: SerialChain, q: torch.Tensor) -> tuple[np.ndarray, np.ndarray]:
    """Link frames R (B, n, 3, 3), t (B, n, 3) at configurations q (B, n), computed per row in
    `ik_kernel` without autograd: what `kinematics.link_frames` gives, for culling."""
    qn = np.ascontiguousarray(q.detach().numpy(), dtype=np.float64)
    B, n = qn.shape
    R, t = np.empty((B, n, 3, 3)), np.empty((B, n, 3))
    ik_kernel.link_frames(_kernel_chain(chain), qn, R, t)
    return R, t


@functools.lru_cache(maxsize=4)
def _kernel_chain(chain: SerialChain) -> tuple[np.ndarray, ...]:
    """(offsets, rotations, axes, frame offset, frame rotation) of `chain` for `ik_kernel`."""
    P, F = chain.placements.numpy(), chain.T_last_frame.numpy()
    return (
        np.ascontiguousarray(P[:, :3, 3]),
        np.ascontiguousarray(P[:, :3, :3]),
        np.array(chain.axes, dtype=np.int64),
        np.ascontiguousarray(F[:3, 3]),
        np.ascontiguousarray(F[:3, :3]),
    )


@dataclass(frozen=True)
class PoseTerms:
    """At IK solutions: the frame pose, the LOCAL Jacobian and its damped pseudo-inverse, the
    manipulability and its gradient, all without autograd (the criterion's gradient uses them
    as constants: see `execution.reach`)."""

    T_base_frame: torch.Tensor  # (B, 4, 4)
    jacobian: torch.Tensor  # (B, 6, n)
    pinv: torch.Tensor  # (B, n, 6) Jᵀ (J Jᵀ + λ² I)⁻¹
    omega: torch.Tensor  # (B,) sqrt(det(J Jᵀ)), 0 where J Jᵀ is singular
    grad_omega: torch.Tensor  # (B, n) dω/dq

    def null_space(self) -> torch.Tensor:
        """(B, n, n) projector I - J⁺J onto the self-motions."""
        return torch.eye(self.pinv.shape[1], dtype=self.pinv.dtype) - self.pinv @ self.jacobian


def pose_terms(chain: SerialChain, q: torch.Tensor, damping: float) -> PoseTerms:
    """`PoseTerms` at configurations q (B, n), computed per row in `ik_kernel`."""
    qn = np.ascontiguousarray(q.detach().numpy(), dtype=np.float64)
    B, n = qn.shape
    T = np.zeros((B, 4, 4))
    T[:, 3, 3] = 1.0
    R, t, J = np.empty((B, 3, 3)), np.empty((B, 3)), np.empty((B, 6, n))
    pinv, omega, grad = np.empty((B, n, 6)), np.empty(B), np.empty((B, n))
    chain_arrays = _kernel_chain(chain)
    eps = MANIPULABILITY_EPS
    ik_kernel.pose_terms(chain_arrays, qn, damping, eps, R, t, J, pinv, omega, grad)
    T[:, :3, :3], T[:, :3, 3] = R, t
    return PoseTerms(*(torch.from_numpy(a) for a in (T, J, pinv, omega, grad)))
