"""IK for a batch of targets: warm start, solve, retry the failures from other seeds.

The solver is DLS (`ik_dls`, vectorised over the batch) or Ipopt (`ik_ipopt`, one NLP per
target). Rows that stay unconverged are retried from the ready pose and from seeded random poses,
except targets that are plainly beyond the arm's reach, which no seed can fix.
"""

from __future__ import annotations

import torch

from gracelang.criteria.execution import ik_dls
from gracelang.criteria.execution.robot import ArmModel

CONVERGED = 1e-5  # ‖body error‖ under which a solution is final and worth remembering
RESTARTS = 8  # seeds per failed target: the ready pose, then seeded random poses
FIRST_OPTIONS = ik_dls.IKOptions()
RESTART_OPTIONS = ik_dls.IKOptions(max_iterations=30)  # a retry that needs more rarely succeeds
RESTART_SEED = 0


def _solve_once(
    arm_model: ArmModel,
    T_base_target: torch.Tensor,
    q0: torch.Tensor,
    solver: str,
    options: ik_dls.IKOptions = FIRST_OPTIONS,
) -> ik_dls.IKResult:
    if solver == "ipopt":
        from gracelang.criteria.execution import ik_ipopt

        return ik_ipopt.solve(arm_model.chain, T_base_target, q0)
    return ik_dls.solve(arm_model.chain, T_base_target, q0, options)


def restart_seeds(arm_model: ArmModel, n: int, restarts: int = RESTARTS) -> torch.Tensor:
    """Seeds (n · restarts, dof), row-major by target: the ready pose, then seeded random
    poses."""
    chain = arm_model.chain
    gen = torch.Generator().manual_seed(RESTART_SEED)
    u = torch.rand(restarts - 1, chain.dof, generator=gen, dtype=torch.float64)
    mid, half = (chain.upper + chain.lower) / 2, (chain.upper - chain.lower) / 2
    per_target = torch.cat((arm_model.q_ready[None], mid + 0.8 * half * (2 * u - 1)))  # (R, dof)
    return per_target.repeat(n, 1)


def in_reach(arm_model: ArmModel, T_base_target: torch.Tensor) -> torch.Tensor:
    """(B,) False for targets that no configuration can reach (too far from the shoulder)."""
    shoulder = torch.tensor(arm_model.shoulder, dtype=T_base_target.dtype)
    return (T_base_target[:, :3, 3] - shoulder).norm(dim=-1) <= arm_model.max_reach


@torch.no_grad()
def solve(
    arm_model: ArmModel,
    T_base_target: torch.Tensor,
    q0: torch.Tensor,
    solver: str = "dls",
    no_retry: torch.Tensor | None = None,
) -> ik_dls.IKResult:
    """Solutions for targets (B, 4, 4) from seeds q0 (B, n), retrying unconverged rows except
    those in `no_retry` (B,) (known hard, see `warm_start`)."""
    result = _solve_once(arm_model, T_base_target, q0, solver)
    q, error, iterations = result.q.clone(), result.error.clone(), result.iterations.clone()
    reachable = in_reach(arm_model, T_base_target)
    if no_retry is not None:
        reachable &= ~no_retry
    retry = torch.nonzero((error.norm(dim=-1) >= CONVERGED) & reachable)[:, 0]
    if retry.numel():
        # all restarts of all failed rows in one batch: the cost is that of a single restart
        targets = T_base_target[retry].repeat_interleave(RESTARTS, 0)
        seeds = restart_seeds(arm_model, retry.numel())
        again = _solve_once(arm_model, targets, seeds, solver, RESTART_OPTIONS)
        norms = again.error.norm(dim=-1).reshape(-1, RESTARTS)
        best = norms.argmin(1) + RESTARTS * torch.arange(retry.numel())
        better = norms.min(1).values < error[retry].norm(dim=-1)
        rows = retry[better]
        q[rows], error[rows] = again.q[best[better]], again.error[best[better]]
        iterations[retry] += again.iterations.reshape(-1, RESTARTS).amax(1)
    return ik_dls.IKResult(q, error, iterations)


def converged(result: ik_dls.IKResult) -> torch.Tensor:
    """(B,) rows whose solution is exact to `CONVERGED`."""
    return result.error.norm(dim=-1) < CONVERGED
