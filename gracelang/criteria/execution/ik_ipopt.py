"""IK as a casadi NLP solved by Ipopt, joint limits as bounds: `solver = "ipopt"`.

min_q ‖p(q) - p*‖² + ½‖R(q) - R*‖²_F + μ‖q - q0‖²  s.t.  lower ≤ q ≤ upper.

The forward kinematics is the same `SerialChain` written symbolically, so both solvers see the
same robot. One NLP is built per chain and reused (targets and seeds are NLP parameters); each
target is one Ipopt solve, which is why this solver is for accuracy checks and hard cases, not the
hot loop (see `benchmarks/bench_criteria.py`).
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import torch

from gracelang.criteria.execution.chain import SerialChain
from gracelang.criteria.execution.ik_dls import IKResult, pose_error
from gracelang.criteria.execution.kinematics import fk
from gracelang.criteria.execution.robot import BACKEND
from gracelang.errors import require_module

REGULARISATION = 1e-9  # μ: picks one solution of the redundant arm without moving the optimum
_IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "print_time": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-10,
    "ipopt.max_iter": 200,
    # L-BFGS: on this 7-DoF problem the exact Hessian (indefinite away from the optimum) needs
    # ~120 iterations and stalls near 1e-6; limited memory takes ~40 and reaches ~1e-8
    "ipopt.hessian_approximation": "limited-memory",
}


def _rotation(ca: Any, axis: int, angle: Any) -> Any:
    c, s = ca.cos(angle), ca.sin(angle)
    if axis == 0:
        return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))
    if axis == 1:
        return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def symbolic_fk(ca: Any, chain: SerialChain, q: Any) -> tuple[Any, Any]:
    """(R (3, 3), t (3,)) of the target frame as casadi expressions of q."""
    R, t = ca.DM.eye(3), ca.DM.zeros(3)
    for k, axis in enumerate(chain.axes):
        P = chain.placements[k].numpy()
        t = t + R @ P[:3, 3]
        R = R @ P[:3, :3] @ _rotation(ca, axis, q[k])
    F = chain.T_last_frame.numpy()
    return R @ F[:3, :3], t + R @ F[:3, 3]


@functools.lru_cache(maxsize=4)
def _solver(chain: SerialChain) -> Any:
    ca = require_module("casadi", BACKEND, "casadi")
    n = chain.dof
    q = ca.SX.sym("q", n)
    p = ca.SX.sym("p", 12 + n)  # target translation (3), rotation row-major (9), seed (n)
    R, t = symbolic_fk(ca, chain, q)
    R_target = ca.reshape(p[3:12], 3, 3).T  # casadi reshapes column-major
    cost = ca.sumsqr(t - p[:3]) + 0.5 * ca.sumsqr(R - R_target)
    cost = cost + REGULARISATION * ca.sumsqr(q - p[12:])
    nlp = {"x": q, "p": p, "f": cost}
    return ca.nlpsol("panda_ik", "ipopt", nlp, _IPOPT_OPTIONS)


@torch.no_grad()
def solve(chain: SerialChain, T_base_target: torch.Tensor, q0: torch.Tensor) -> IKResult:
    """Solve each target (B, 4, 4) from its seed q0 (B, n); same result type as DLS."""
    solver = _solver(chain)
    lower, upper = chain.lower.numpy(), chain.upper.numpy()
    targets = T_base_target.numpy()
    seeds = np.clip(q0.numpy(), lower, upper)
    q = np.empty_like(seeds)
    iterations = np.zeros(len(seeds), dtype=np.int64)
    for b in range(len(seeds)):  # Ipopt solves one NLP at a time
        params = np.concatenate((targets[b, :3, 3], targets[b, :3, :3].reshape(-1), seeds[b]))
        sol = solver(x0=seeds[b], p=params, lbx=lower, ubx=upper)
        q[b] = np.asarray(sol["x"]).reshape(-1)
        iterations[b] = int(solver.stats().get("iter_count", 0))
    q_t = torch.from_numpy(np.clip(q, lower, upper))
    error = pose_error(fk(chain, q_t), T_base_target)
    return IKResult(q_t, error, torch.from_numpy(iterations))
