"""execution.plan: the paths from the ready pose, what blocks them, the gradient through the
spheres that matter, and the IK solution shared with execution.reach."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.context import Context
from gracelang.criteria.collision import arm_clearance, arm_spheres
from gracelang.criteria.execution import ik, kinematics, plan
from gracelang.criteria.execution.plan import PlanCriterion
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import load_panda
from gracelang.criteria.execution.warm_start import store_for
from gracelang.geometry.gripper import T_GRASP_PANDA_HAND

T_HAND_GRASP = torch.from_numpy(np.linalg.inv(T_GRASP_PANDA_HAND))
Q_FAR = (-0.9, 0.5, -0.3, -1.6, 0.3, 2.0, 0.2)  # [rad] a pose well away from the ready pose


def _context(cloud: np.ndarray | None, q: torch.Tensor) -> Context:
    """A context whose IK lands on q (B, n) for grasps at FK(q) and no pre-grasp."""
    context = Context(environment_points=cloud)
    T_hand = kinematics.fk(load_panda().chain, q)
    store_for(context.cache, 7).add(T_hand, q, torch.ones(len(q), dtype=torch.bool))
    return context


def _grasps(q: torch.Tensor) -> torch.Tensor:
    return kinematics.fk(load_panda().chain, q) @ T_HAND_GRASP


def _centres(q: torch.Tensor) -> torch.Tensor:
    """(B, S, 3) the arm spheres' centres at q (B, n)."""
    spheres = arm_spheres.load()
    R, t = kinematics.link_frames(load_panda().chain, q)
    return (R[:, spheres.link] @ spheres.centres[None, :, :, None])[..., 0] + t[:, spheres.link]


def _ball(centre: np.ndarray, radius: float, n: int = 400) -> np.ndarray:
    rng = np.random.default_rng(0)
    v = rng.normal(size=(n, 3))
    v *= radius * rng.uniform(size=(n, 1)) ** (1 / 3) / np.linalg.norm(v, axis=1, keepdims=True)
    return centre + v


def test_paths_start_after_the_ready_pose_and_end_at_the_solution():
    panda = load_panda()
    q = torch.tensor([Q_FAR], dtype=torch.float64)
    paths = PlanCriterion(states=4).paths(panda, q)
    assert paths.shape == (3, 1, 8, 7)  # straight, raised, lowered; 2 × 4 states each
    assert torch.allclose(paths[:, 0, -1], q.expand(3, 7))
    straight = paths[0, 0]
    assert torch.allclose(straight[3], 0.5 * (panda.q_ready + q[0]))  # s = 4/8: the middle
    up, down = (kinematics.fk(panda.chain, paths[k, :, 3])[0, 2, 3] for k in (1, 2))
    middle = kinematics.fk(panda.chain, straight[3:4])[0, 2, 3]
    assert float(up - middle) > 0.1 and float(middle - down) > 0.1  # lift 0.2 m, damped
    assert PlanCriterion(states=4, lift=0.0).paths(panda, q).shape == (1, 1, 8, 7)


def test_nothing_in_the_way_is_the_horizon_and_an_obstacle_on_every_path_blocks():
    q = torch.tensor([Q_FAR], dtype=torch.float64)
    criterion = PlanCriterion(pregrasp=0.0)
    free = criterion.logits(_grasps(q), _context(None, q))
    assert float(torch.sigmoid(free)) > 0.99
    # a ball around the arm's elbow where all three paths end: no path reaches the solution
    elbow = _centres(q)[0, arm_spheres.load().link == 3].mean(0).numpy()
    blocked = criterion.logits(_grasps(q), _context(_ball(elbow, 0.05), q))
    assert float(torch.sigmoid(blocked)) < 0.01


def test_an_obstacle_on_the_straight_line_leaves_a_via_path():
    panda = load_panda()
    q = torch.tensor([Q_FAR], dtype=torch.float64)
    criterion = PlanCriterion(pregrasp=0.0)
    straight = criterion.paths(panda, q)[0, 0]
    hand = kinematics.fk(panda.chain, straight[2:3])[0, :3, 3].numpy()  # a quarter of the way
    context = _context(_ball(hand, 0.03), q)
    d = criterion.distances(_grasps(q), context)
    alone = PlanCriterion(pregrasp=0.0, lift=0.0).distances(_grasps(q), context)
    assert float(alone) < 0.0 < float(d)  # the straight line collides, a via path is clear


def test_the_gradient_through_the_spheres_that_matter_is_the_whole_one(monkeypatch):
    q = torch.tensor([Q_FAR, (0.4, 0.1, 0.2, -2.0, -0.2, 2.1, 1.0)], dtype=torch.float64)
    elbow = _centres(q)[:, arm_spheres.load().link == 3].mean(1).numpy()
    above = np.array([0.0, 0.0, 0.16])  # [m]
    cloud = np.concatenate([_ball(c + above, 0.04) for c in elbow])
    criterion = PlanCriterion(pregrasp=0.0)

    def gradient() -> tuple[torch.Tensor, torch.Tensor]:
        T = _grasps(q).requires_grad_(True)
        d = criterion.distances(T, _context(cloud, q))
        (g,) = torch.autograd.grad(d.sum(), T)
        return d.detach(), g

    d, mine = gradient()
    assert float(d.min()) < criterion.horizon - 0.02  # near enough to have a gradient
    # every sphere short of the horizon differentiated
    monkeypatch.setattr(plan, "_least", lambda d, P, B, tau: torch.full_like(d[:, :1], 1.0))
    d_all, whole = gradient()
    assert torch.allclose(d, d_all, atol=1e-12)
    assert whole.abs().max() > 0.05  # [m per unit of T]: the obstacles are near
    assert torch.allclose(mine, whole, rtol=1e-9, atol=1e-9)


def test_the_pregrasp_solution_is_shared_with_reach(monkeypatch):
    calls = []
    solve = ik.solve
    monkeypatch.setattr(ik, "solve", lambda *a, **k: calls.append(1) or solve(*a, **k))
    q = torch.tensor([Q_FAR], dtype=torch.float64)
    T = _grasps(q).requires_grad_(True)
    context = _context(None, q)
    ReachCriterion(pregrasp=0.05).logits(T, context)
    PlanCriterion(pregrasp=0.05).logits(T, context)
    assert len(calls) == 2  # the grasp and the pre-grasp, once each


def test_the_obstacles_are_built_once_per_context_and_horizon():
    q = torch.tensor([Q_FAR], dtype=torch.float64)
    context = _context(np.zeros((1, 3)) + 3.0, q)
    a = PlanCriterion(pregrasp=0.0)
    a.distances(_grasps(q), context)
    first = arm_clearance.for_context(context, a.horizon, a.settings["smoothing"])
    a.distances(_grasps(q), context)
    assert arm_clearance.for_context(context, a.horizon, a.settings["smoothing"]) is first
    other = arm_clearance.for_context(context, a.horizon + 0.01, a.settings["smoothing"])
    assert other is not first and other.horizon == a.horizon + 0.01
