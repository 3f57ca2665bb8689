"""execution.reach: IK accuracy and failure reporting, manipulability, gradients, bad input."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import Context
from gracelang.criteria.execution import ik, ik_dls, ik_ipopt, kinematics
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import load_panda
from gracelang.criteria.execution.warm_start import store_for
from gracelang.criteria.logit_ops import logit_and
from gracelang.errors import BackendError
from gracelang.geometry import se3
from gracelang.geometry.gripper import T_GRASP_PANDA_HAND
from tests.criteria.gradcheck import assert_tangent_gradients

T_HAND_GRASP = torch.from_numpy(np.linalg.inv(T_GRASP_PANDA_HAND))


def _reachable(n: int, seed: int, spread: float = 0.6) -> tuple[torch.Tensor, torch.Tensor]:
    """Random configurations around the ready pose (n, 7) and their grasps T_base_grasp."""
    panda = load_panda()
    gen = torch.Generator().manual_seed(seed)
    q = panda.q_ready + spread * (2 * torch.rand(n, 7, generator=gen, dtype=torch.float64) - 1)
    q = torch.minimum(torch.maximum(q, panda.chain.lower), panda.chain.upper)
    return q, kinematics.fk(panda.chain, q) @ T_HAND_GRASP


def test_ik_reaches_random_reachable_targets_within_limits():
    panda = load_panda()
    _, T_grasp = _reachable(200, seed=0)
    T_target = T_grasp @ torch.from_numpy(T_GRASP_PANDA_HAND)
    result = ik.solve(panda, T_target, panda.q_ready.expand(200, -1))
    reached = kinematics.fk(panda.chain, result.q)
    d = se3.distance(reached, T_target)
    assert (d < 1e-5).float().mean() >= 0.99
    assert ((result.q >= panda.chain.lower) & (result.q <= panda.chain.upper)).all()


def test_unreachable_targets_are_reported_as_failures():
    T = torch.eye(4, dtype=torch.float64).repeat(3, 1, 1)
    T[:, :3, 3] = torch.tensor([[2.0, 0.0, 0.5], [0.0, 0.0, -1.5], [0.9, 0.0, 0.3]])
    criterion = ReachCriterion()
    out = criterion.solve(T, Context())
    assert (out["grasp_distance"] > criterion.settings["ik_tolerance"]).all()
    logits = criterion.logits(T, Context())
    assert (logits < -100).all()


def test_reached_well_conditioned_grasp_is_likely_and_singular_one_is_not():
    panda = load_panda()
    q = torch.tensor(
        [list(panda.q_ready), [0.0, 0.0, 0.0, -0.47, 0.0, 0.0, 0.0]], dtype=torch.float64
    )  # second: wrist centre on the joint-1 axis
    T = kinematics.fk(panda.chain, q) @ T_HAND_GRASP
    context = Context()
    store_for(context.cache, 7).add(
        T @ torch.from_numpy(T_GRASP_PANDA_HAND), q, torch.tensor([True, True])
    )  # IK starts at these solutions
    criterion = ReachCriterion(pregrasp=0.0)
    p = torch.sigmoid(criterion.logits(T, context))
    omega = criterion.solve(T, context)["grasp_omega"]
    assert omega[1] < 1e-4 < 0.05 < omega[0]
    assert p[0] > 0.999 and p[1] < 0.3  # σ(C (0 - ω_min)) = σ(-1) is the floor of this branch


def test_gradient_through_the_ik_solution_alone_is_exact():
    """Without a pre-grasp, whose solution follows the grasp's only to first order (the default
    settings are checked in test_gradients.py), the implicit gradient J⁺ matches to 1e-4."""
    _, T = _reachable(6, seed=1, spread=0.4)
    assert_tangent_gradients(ReachCriterion(pregrasp=0.0), T, Context(), tolerance=1e-4)


def test_gradient_on_the_failure_branch_points_back_to_reach():
    # out of reach, d is differentiated with q* fixed: a step along the gradient must bring the
    # grasp closer to the arm and raise the logit once IK is solved again
    T = torch.eye(4, dtype=torch.float64)[None].clone()
    T[0, :3, 3] = torch.tensor([1.2, 0.0, 0.4])
    criterion = ReachCriterion(sharpness=10.0)
    delta = torch.zeros(1, 6, dtype=torch.float64, requires_grad=True)
    before = criterion.logits(se3.perturb(T, delta), Context())
    before.sum().backward()
    assert torch.isfinite(delta.grad).all()
    step = torch.zeros(1, 6, dtype=torch.float64)
    step[:, :3] = 0.05 * delta.grad[:, :3] / delta.grad[:, :3].norm()
    moved = se3.perturb(T, step)
    assert moved[0, 0, 3] < T[0, 0, 3]
    assert criterion.logits(moved, Context()) > before.detach()


def test_warm_start_reuses_solutions_and_converges_faster():
    panda = load_panda()
    _, T = _reachable(100, seed=3)
    context = Context()
    ReachCriterion().logits(T, context)
    assert len(store_for(context.cache, 7)) > 90
    child = se3.perturb(T, torch.full((100, 6), 1e-3, dtype=torch.float64))
    T_target = child @ torch.from_numpy(T_GRASP_PANDA_HAND)
    seeds, hard = store_for(context.cache, 7).seeds(T_target, None)
    assert not hard.any()  # every parent was solved: no child is near a remembered failure
    warm = ik_dls.solve(panda.chain, T_target, seeds)
    cold = ik_dls.solve(panda.chain, T_target, panda.q_ready.expand(100, -1))
    assert warm.iterations.float().mean() < cold.iterations.float().mean()


def test_children_of_unreachable_targets_are_marked_hard_and_not_retried():
    context = Context()
    far = torch.eye(4, dtype=torch.float64).repeat(20, 1, 1)
    far[:, :3, 3] = torch.tensor([0.0, 0.85, 0.9], dtype=torch.float64)  # above and beside
    far[:, :3, :3] = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))
    ReachCriterion(pregrasp=0.0).logits(far, context)
    store = store_for(context.cache, 7)
    assert not store.solved.any()
    child = se3.perturb(far, torch.full((20, 6), 2e-3, dtype=torch.float64))
    _, hard = store.seeds(child @ torch.from_numpy(T_GRASP_PANDA_HAND), None)
    assert hard.all()


def test_ipopt_agrees_with_dls_on_reachable_targets():
    panda = load_panda()
    _, T = _reachable(4, seed=4)
    T_target = T @ torch.from_numpy(T_GRASP_PANDA_HAND)
    result = ik_ipopt.solve(panda.chain, T_target, panda.q_ready.expand(4, -1))
    assert (result.error.norm(dim=-1) < 1e-5).all()
    assert ((result.q >= panda.chain.lower - 1e-9) & (result.q <= panda.chain.upper + 1e-9)).all()
    p_ipopt = ReachCriterion(solver="ipopt").logits(T, Context())
    p_dls = ReachCriterion().logits(T, Context())
    assert ((p_ipopt > 0) == (p_dls > 0)).all()


def test_robot_base_far_away_gives_zero_probability_and_finite_gradient():
    T = torch.eye(4, dtype=torch.float64)[None].repeat(2, 1, 1).requires_grad_(True)
    base = np.eye(4)
    base[:3, 3] = [50.0, 0.0, 0.0]
    logits = ReachCriterion().logits(T, Context(T_world_base=base))
    logits.sum().backward()
    assert (torch.sigmoid(logits) < 1e-6).all() and torch.isfinite(T.grad).all()


def test_bad_grasps_are_clear_errors():
    T = torch.eye(4, dtype=torch.float64)[None].repeat(2, 1, 1)
    T[1, 0, 0] = float("nan")
    with pytest.raises(BackendError, match="not rigid"):
        ReachCriterion().logits(T, Context())
    with pytest.raises(BackendError, match="shape"):
        ReachCriterion().logits(torch.eye(4, dtype=torch.float64), Context())


def test_logit_and_is_the_logit_of_the_product():
    a = torch.tensor([-800.0, -3.0, 0.0, 2.0, 900.0], dtype=torch.float64)
    b = torch.tensor([5.0, 1.0, 0.0, -2.0, 700.0], dtype=torch.float64)
    p = torch.sigmoid(logit_and(a, b))
    assert torch.allclose(p, torch.sigmoid(a) * torch.sigmoid(b), atol=1e-15)
    assert torch.isfinite(logit_and(a, b)).all()
