"""A free arm for the same hand pose: where the arm's IK solution collides, solve again from other
seeds and keep the clearest converged solution.

A 7-joint arm such as the Panda has one redundant joint, so a hand pose is reached by a
one-parameter family of configurations; every arm has several branches (elbow up or down, wrist
flipped). The first solution the warm-started DLS finds is the one nearest its seed, not the one
that keeps the forearm out of a shelf board. Rows whose clearance is short get candidates: a walk
along the self-motion from the first solution both ways (the elbow's swivel; a 6-joint arm has
none), the nearest remembered *free* configuration and `ik`'s restart seeds (the ready pose and
seeded random poses, for the other branches), solved in one batch; the clearest converged candidate
replaces the first solution when it is clearer. Free solutions are remembered in `Context.cache`,
so a child of a freed parent starts from its parent's free arm and is usually clear at once; so are
searches that found nothing free, and a pose next to one of those (`warm_start.FAILURE_RADIUS`) is
not searched again, as `ik` does not restart next to a remembered IK failure.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields

import torch

from gracelang.criteria.execution import arm, ik, ik_dls
from gracelang.criteria.execution.arm import PoseSolution
from gracelang.criteria.execution.ik_dls import IKResult, PoseTerms
from gracelang.criteria.execution.robot import ArmModel
from gracelang.criteria.execution.warm_start import WarmStartStore, store_for

STORE_KEY = "execution.free_arm/solutions"
RESTARTS = 3  # the ready pose and two random ones: other branches (elbow, wrist) than the walk's
OPTIONS = ik_dls.IKOptions(max_iterations=30)  # as ik's restarts: a retry needing more rarely helps

SEARCH_BUDGET = 32  # rows per call that get the walk and the restarts
WALK_STEPS = 4  # configurations each way along the self-motion from the first solution
WALK_STEP = 0.75  # [rad] joint-space length of a step, before projecting back onto the pose
WALK_OPTIONS = ik_dls.IKOptions(max_iterations=8)

ClearanceFn = Callable[[torch.Tensor], torch.Tensor]  # q (B, n) -> d_min (B,) [m]


def free_store(cache: dict, dof: int) -> WarmStartStore:
    """The context's memory of free configurations (and of searches that found none)."""
    return store_for(cache, dof, STORE_KEY)


def self_motion_walk(
    arm_model: ArmModel, T_base_target: torch.Tensor, q_first: torch.Tensor
) -> torch.Tensor:
    """(M, 2 · WALK_STEPS, n) configurations along the self-motion through q_first (M, n), both
    ways: a step along the null space of J (rank 1 for the 7-DoF arm, so its largest column is
    the direction), kept pointing the same way, then DLS back onto the hand pose. This is the
    elbow's swivel about the shoulder-wrist axis, which random restarts sample only by luck."""
    out = []
    for sign in (1.0, -1.0):
        q, heading = q_first, None
        for _ in range(WALK_STEPS):
            N = ik_dls.pose_terms(arm_model.chain, q, arm.PSEUDO_INVERSE_DAMPING).null_space()
            if heading is None:
                column = N.norm(dim=1).argmax(1)  # (M,) N's largest column: the null direction
                heading = sign * N[torch.arange(len(q)), :, column]
            direction = (N @ heading[:, :, None])[:, :, 0]
            direction = direction / direction.norm(dim=1, keepdim=True).clamp_min(1e-12)
            q = ik_dls.solve(
                arm_model.chain, T_base_target, q + WALK_STEP * direction, WALK_OPTIONS
            ).q
            heading = direction
            out.append(q)
    return torch.stack(out, 1)


def search(
    arm_model: ArmModel,
    pose: PoseSolution,
    d_first: torch.Tensor,
    clearance_of: ClearanceFn,
    clearance: float,
    cache: dict,
) -> tuple[PoseSolution, torch.Tensor, torch.Tensor]:
    """`pose` with the rows whose arm is closer than `clearance` [m] (d_first (B,), the arm's
    clearance at `pose`) solved again for a clearer arm (see the module doc), the indices of
    the rows that changed, and for each of them the row of its new configuration in the one
    batch of candidates that `clearance_of` was called with (so that the caller can keep what
    it measured there); rows that did not converge are left as they are.

    A row next to a remembered free arm tries that one only; a row next to a remembered search
    that found nothing is not searched; the others (at most SEARCH_BUDGET per call, so that a
    batch deep in clutter costs a bounded time) get the walk and the restarts.
    """
    no_change = torch.zeros(0, dtype=torch.int64)
    with torch.no_grad():
        store = free_store(cache, arm_model.chain.dof)
        targets = pose.T_base_target.detach()
        short = torch.nonzero(pose.converged & (d_first < clearance))[:, 0]
        remembered, near, was_free = store.neighbours(targets[short], arm_model.q_ready)
        quick = short[near & was_free]
        full = short[~near][:SEARCH_BUDGET]
        seeds = [remembered[near & was_free, None]]
        if full.numel():
            M = full.numel()
            restarts = ik.restart_seeds(arm_model, M, RESTARTS).reshape(M, RESTARTS, -1)
            if arm_model.chain.dof > 6:  # a redundant arm: its self-motion first
                walk = self_motion_walk(arm_model, targets[full], pose.result.q[full])
                restarts = torch.cat((walk, restarts), 1)
            seeds.append(restarts)
        groups = [(r, c) for r, c in zip((quick, full), seeds, strict=False) if r.numel()]
        q, error = pose.result.q.clone(), pose.result.error.clone()
        d_final = d_first.clone()
        changed_rows, picked = no_change, no_change
        if groups:
            rows, chosen, again, d_best = _clearest(arm_model, targets, groups, clearance_of)
            better = d_best > d_first[rows]
            changed_rows, picked = rows[better], chosen[better]
            q[changed_rows], error[changed_rows] = again.q[picked], again.error[picked]
            d_final[changed_rows] = d_best[better]
        free = pose.converged & (d_final >= clearance)
        searched = torch.zeros(len(q), dtype=torch.bool)
        searched[full] = True
        kept = free | searched  # free rows, and full searches as failures: not searched again
        store.add(targets[kept], q[kept], free[kept])
    if changed_rows.numel() == 0:
        return pose, no_change, no_change
    return _with_rows(arm_model, pose, changed_rows, q, error), changed_rows, picked


def _with_rows(
    arm_model: ArmModel,
    pose: PoseSolution,
    rows: torch.Tensor,
    q: torch.Tensor,
    error: torch.Tensor,
) -> PoseSolution:
    """`pose` with the solutions (q, error) (B, ...) of `rows`: their kernel terms and their
    differentiable solutions made afresh, the other rows' kept."""
    terms = ik_dls.pose_terms(arm_model.chain, q[rows], arm.PSEUDO_INVERSE_DAMPING)
    T_rows = pose.T_base_target[rows]
    result = IKResult(q[rows], error[rows], pose.result.iterations[rows])
    q_star = pose.q_star.index_put((rows,), arm.implicit_solution(result, terms, T_rows))
    merged = PoseTerms(
        *(
            getattr(pose.terms, f.name).index_put((rows,), getattr(terms, f.name))
            for f in fields(PoseTerms)
        )
    )
    return PoseSolution(
        IKResult(q, error, pose.result.iterations), merged, pose.T_base_target, q_star
    )


def _clearest(
    arm_model: ArmModel,
    targets: torch.Tensor,
    groups: list[tuple[torch.Tensor, torch.Tensor]],
    clearance_of: ClearanceFn,
) -> tuple[torch.Tensor, torch.Tensor, IKResult, torch.Tensor]:
    """The clearest converged solution of each row, from the groups' (rows (M,), seeds (M, k,
    n)) candidates, all solved and measured in one batch: rows (R,), the index of each row's
    chosen candidate (R,), the candidates' solutions (N rows) and each row's clearance (R,)
    (-inf where no candidate of the row converged)."""
    rows = torch.cat([r for r, _ in groups])
    k_of = torch.cat([torch.full((len(r),), c.shape[1]) for r, c in groups])
    owner = torch.repeat_interleave(torch.arange(len(rows)), k_of)  # (N,) candidate -> row
    seeds = torch.cat([c.reshape(-1, c.shape[-1]) for _, c in groups])
    again = ik_dls.solve(arm_model.chain, targets[rows][owner], seeds, OPTIONS)
    d = torch.where(ik.converged(again), clearance_of(again.q), -torch.inf)  # (N,)
    best_d = torch.full((len(rows),), -torch.inf, dtype=d.dtype).scatter_reduce(0, owner, d, "amax")
    first = torch.arange(len(d))
    chosen = torch.full((len(rows),), len(d)).scatter_reduce(
        0, owner, torch.where(d == best_d[owner], first, len(d)), "amin"
    )
    return rows, chosen, again, best_d
