"""collision.robot: the spheres enclose the links, the arm's clearance, its gradient through IK,
the free-arm search, and the IK solution shared with execution.reach."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import Context, Mesh
from gracelang.criteria.collision import arm_spheres
from gracelang.criteria.collision.robot import RobotCollision
from gracelang.criteria.execution import arm, free_arm, ik, kinematics
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import load_panda
from gracelang.criteria.execution.warm_start import store_for
from gracelang.geometry import se3
from gracelang.geometry.gripper import T_GRASP_PANDA_HAND
from tests.criteria.gradcheck import assert_tangent_gradients

T_HAND_GRASP = torch.from_numpy(np.linalg.inv(T_GRASP_PANDA_HAND))
Q_ELBOW_OUT = (0.3, 0.2, 0.1, -2.0, 0.0, 2.2, 0.8)  # [rad] a reachable, well-conditioned pose


def _grasps(q: torch.Tensor) -> torch.Tensor:
    """World grasps (B, 4, 4) whose panda_hand targets are FK(q) (base = world)."""
    return kinematics.fk(load_panda().chain, q) @ T_HAND_GRASP


def _context(cloud: np.ndarray | None, q: torch.Tensor) -> Context:
    """A context whose IK starts at q (B, n): the solutions are q's own arm poses."""
    context = Context(environment_points=cloud)
    T_hand = kinematics.fk(load_panda().chain, q)
    store_for(context.cache, 7).add(T_hand, q, torch.ones(len(q), dtype=torch.bool))
    return context


def _sphere_centres(q: torch.Tensor) -> torch.Tensor:
    """(B, S, 3) sphere centres of configurations q (B, n) in the base frame."""
    spheres = arm_spheres.load()
    R, t = kinematics.link_frames(load_panda().chain, q)
    return (R[:, spheres.link] @ spheres.centres[None, :, :, None])[..., 0] + t[:, spheres.link]


def _blob(centre, radius: float = 0.02, n: int = 300, seed: int = 0) -> np.ndarray:
    """n points in a ball: an obstacle."""
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3))
    v *= (radius * rng.uniform(size=(n, 1)) ** (1 / 3)) / np.linalg.norm(v, axis=1, keepdims=True)
    return np.asarray(centre) + v


def test_spheres_enclose_every_link_collision_mesh():
    trimesh = pytest.importorskip("trimesh")
    from gracelang.criteria.collision.fit_arm_spheres import collision_mesh_dir

    spheres = arm_spheres.load()
    for k, link in enumerate(arm_spheres.ARM_LINKS):
        mesh = trimesh.load(collision_mesh_dir() / f"{link.removeprefix('panda_')}.stl")
        samples, _ = trimesh.sample.sample_surface(mesh, 5000, seed=1)  # not the fitting seed
        points = torch.from_numpy(np.concatenate([mesh.vertices, samples]))
        mine = spheres.link == k
        gap = (points[:, None] - spheres.centres[mine][None]).norm(dim=-1) - spheres.radii[mine]
        assert gap.min(1).values.max() <= 0.0, f"{link}: a surface point outside every sphere"


def test_link_frames_match_pinocchio():
    pin = pytest.importorskip("pinocchio")
    panda = load_panda()
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    R, t = kinematics.link_frames(panda.chain, q)
    pin.forwardKinematics(panda.model, panda.data, q[0].numpy())
    pin.updateFramePlacements(panda.model, panda.data)
    for k, link in enumerate(arm_spheres.ARM_LINKS):
        placement = panda.data.oMf[panda.model.getFrameId(link)]
        assert np.allclose(placement.rotation, R[0, k].numpy(), atol=1e-10)
        assert np.allclose(placement.translation, t[0, k].numpy(), atol=1e-10)


def test_empty_cloud_is_clear_and_a_cloud_on_the_forearm_is_not():
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    T = _grasps(q)
    criterion = RobotCollision(free_arm=False)
    assert torch.sigmoid(criterion.logits(T, Context())) > 0.999
    forearm = _sphere_centres(q)[0, arm_spheres.load().link == 4].mean(0).numpy()
    hit = _context(_blob(forearm), q)
    assert torch.sigmoid(criterion.logits(T, hit)) < 1e-3
    far = _context(_blob(forearm + np.array([0.0, 0.0, 2.0])), q)
    assert torch.sigmoid(criterion.logits(T, far)) > 0.999


def test_distance_is_the_sphere_gap_to_the_nearest_point():
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    centres = _sphere_centres(q)[0]
    spheres = arm_spheres.load()
    point = centres[30] + torch.tensor([0.0, 0.0, spheres.radii[30] + 0.01])  # 1 cm off sphere 30
    criterion = RobotCollision(free_arm=False, pregrasp=0.0)
    d = criterion.distances(_grasps(q), _context(point[None].numpy(), q))
    exact = ((centres - point).norm(dim=1) - spheres.radii).min()
    assert float(exact) <= 0.01 + 1e-9
    tau = criterion.settings["smoothing"]
    assert float(exact) - tau * np.log(len(spheres) + 1) - 1e-9 <= float(d) <= float(exact) + 1e-9


def test_gradient_matches_finite_differences_through_ik_solved_afresh():
    """Every evaluation solves IK from q (a fresh context, no warm start from the last one)."""
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    forearm = _sphere_centres(q)[0, arm_spheres.load().link == 3].mean(0).numpy()
    cloud = _blob(forearm + np.array([0.0, 0.12, 0.0]), radius=0.005, n=20)
    criterion = RobotCollision(free_arm=False)
    T0 = _grasps(q)
    d = criterion.distances(T0, _context(cloud, q))
    assert float(d) < criterion.horizon - 1e-3, "the obstacle must be within the horizon"
    assert_tangent_gradients(criterion, T0, lambda: _context(cloud, q), tolerance=5e-3)


def test_gradient_of_a_scene_of_boxes_without_a_cloud():
    """Every sphere near the arm measures to a box: there is no cloud point to differentiate."""
    from gracelang.context import Box, SceneGeometry

    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    top = float((_sphere_centres(q)[0, :, 2] + arm_spheres.load().radii).max())
    board = np.eye(4)
    board[:3, 3] = [0.3, 0.0, top + 0.01 + 0.02]  # a 4 cm board 1 cm above the arm
    context = _context(None, q)
    context.scene = SceneGeometry(boxes=(Box(board, np.array([0.3, 0.3, 0.02])),))
    criterion = RobotCollision(free_arm=False, pregrasp=0.0)
    assert float(criterion.distances(_grasps(q), context)) < criterion.horizon - 1e-3
    assert_tangent_gradients(criterion, _grasps(q), context)


def test_free_arm_finds_another_configuration_for_the_same_hand_pose():
    panda = load_panda()
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    T = _grasps(q)
    elbow = _sphere_centres(q)[0, arm_spheres.load().link == 3].mean(0).numpy()
    cloud = _blob(elbow, radius=0.03)
    stuck = RobotCollision(free_arm=False, pregrasp=0.0).logits(T, _context(cloud, q))
    context = _context(cloud, q)  # the first solution is the colliding one
    freed = RobotCollision(free_arm=True, pregrasp=0.0).logits(T, context)
    assert torch.sigmoid(stuck) < 0.01 < 0.99 < torch.sigmoid(freed)
    # the criterion's free configuration still puts the hand on the grasp
    q_free = free_arm.free_store(context.cache, 7).q[-1:]
    reached = kinematics.fk(panda.chain, torch.from_numpy(q_free))
    assert float(se3.distance(reached, T @ torch.from_numpy(T_GRASP_PANDA_HAND))) < 1e-4


def test_reach_and_robot_share_one_ik_solve(monkeypatch):
    calls = []
    solve = ik.solve
    monkeypatch.setattr(ik, "solve", lambda *a, **k: calls.append(1) or solve(*a, **k))
    q = torch.tensor([Q_ELBOW_OUT, Q_ELBOW_OUT], dtype=torch.float64)
    T = _grasps(q).requires_grad_(True)
    context = Context(environment_points=_blob([2.0, 2.0, 2.0]))
    ReachCriterion(pregrasp=0.05).logits(T, context)
    RobotCollision(pregrasp=0.05).logits(T, context)
    assert len(calls) == 2  # the grasp and the pre-grasp, once each
    RobotCollision(pregrasp=0.08).logits(T, context)  # another pre-grasp: solved afresh
    assert len(calls) == 4


def test_pregrasp_configurations_are_the_judged_arm_at_the_pregrasp():
    panda = load_panda()
    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    T = _grasps(q)
    elbow = _sphere_centres(q)[0, arm_spheres.load().link == 3].mean(0).numpy()
    context = _context(_blob(elbow, radius=0.03), q)
    criterion = RobotCollision(pregrasp=0.05)
    q_pre = torch.from_numpy(criterion.pregrasp_configurations(T, context))
    T_pre = T @ arm.translation_z(-0.05) @ torch.from_numpy(T_GRASP_PANDA_HAND)
    assert float(se3.distance(kinematics.fk(panda.chain, q_pre), T_pre)) < 1e-4
    clearance = criterion._clearance(context)
    d = clearance.smooth_min(clearance.measure(panda, q_pre).d)
    assert float(d) > criterion.settings["clearance"]  # the free arm, not the first solution


def test_a_scene_box_counts_where_the_cloud_has_no_points_and_is_exact():
    from gracelang.context import Box, SceneGeometry

    q = torch.tensor([Q_ELBOW_OUT], dtype=torch.float64)
    T = _grasps(q)
    centres = _sphere_centres(q)[0]
    spheres = arm_spheres.load()
    box = np.eye(4)
    top = float((centres[:, 2] + spheres.radii).max())  # a board 1 cm above the arm's top
    box[:3, 3] = [*centres[40, :2].numpy(), top + 0.06]
    context = _context(None, q)
    context.scene = SceneGeometry(boxes=(Box(box, np.array([0.05, 0.05, 0.05])),))
    criterion = RobotCollision(free_arm=False, pregrasp=0.0)
    d = float(criterion.distances(T, context))
    outside = np.maximum(np.abs(centres.numpy() - box[:3, 3]) - 0.05, 0.0)  # the box is upright
    exact = float((np.linalg.norm(outside, axis=1) - spheres.radii.numpy()).min())
    assert 0.0 < exact < criterion.horizon - 0.01  # clear, and near enough to count
    tau = criterion.settings["smoothing"]
    assert exact - tau * np.log(len(spheres) + 1) - 1e-6 <= d <= exact + 1e-6
    # the same board as a mesh: points on its faces
    import trimesh

    mesh = trimesh.creation.box(extents=[0.1] * 3, transform=box)
    context = _context(None, q)
    context.scene = SceneGeometry(meshes=(Mesh(mesh.vertices, mesh.faces),))
    d_mesh = float(RobotCollision(free_arm=False, pregrasp=0.0).distances(T, context))
    assert abs(d_mesh - d) < 0.005  # the points are 5 mm apart


def _cluttered(q: torch.Tensor, seed: int = 0):
    """The criterion's obstacles for a cloud and two turned boxes around the arm at q (B, n),
    near enough to many of its spheres."""
    from gracelang.context import Box, SceneGeometry

    rng = np.random.default_rng(seed)
    centres = _sphere_centres(q).reshape(-1, 3).numpy()
    cloud = centres[rng.choice(len(centres), 40)] + rng.normal(scale=0.05, size=(40, 3))
    boxes = []
    for k in rng.choice(len(centres), 2):
        T = se3.exp(torch.from_numpy(rng.normal(size=6))).numpy()
        T[:3, 3] = centres[k] + rng.normal(scale=0.05, size=3)
        boxes.append(Box(T, rng.uniform(0.01, 0.06, 3)))
    context = Context(environment_points=cloud, scene=SceneGeometry(boxes=tuple(boxes)))
    return RobotCollision(free_arm=False, pregrasp=0.0)._clearance(context)


def _brute_force(clearance, q: torch.Tensor) -> torch.Tensor:
    """(B, S) every sphere's signed distance to every cloud point and box, capped."""
    from gracelang.criteria.collision.robot import to_boxes

    c = _sphere_centres(q)
    radii = arm_spheres.load().radii
    to_cloud = (c[:, :, None] - clearance.points[None, None]).norm(dim=-1).amin(-1)
    to_box = to_boxes(c, clearance.T_base_boxes, clearance.box_halves)
    return (torch.minimum(to_cloud, to_box) - radii).clamp_max(clearance.horizon)


def test_measured_distances_are_every_sphere_s_gap_to_cloud_and_boxes():
    panda = load_panda()
    gen = torch.Generator().manual_seed(3)
    q = panda.q_ready + 0.6 * torch.randn(64, 7, generator=gen, dtype=torch.float64)
    clearance = _cluttered(q)
    measured = clearance.measure(panda, q)
    exact = _brute_force(clearance, q)
    assert int((exact < clearance.horizon).sum()) > 200  # the culling had work to do
    assert torch.allclose(measured.d, exact, atol=1e-12)


def test_only_terms_that_matter_are_differentiated_and_the_gradient_is_the_whole_one():
    panda = load_panda()
    gen = torch.Generator().manual_seed(4)
    q = panda.q_ready + 0.6 * torch.randn(32, 7, generator=gen, dtype=torch.float64)
    clearance = _cluttered(q, seed=1)
    q_mine, q_all = q.clone().requires_grad_(True), q.clone().requires_grad_(True)
    mine = clearance.smooth_min(
        clearance.differentiable(panda, q_mine, clearance.measure(panda, q))
    )
    whole = clearance.smooth_min(_brute_force(clearance, q_all))
    assert torch.allclose(mine, whole, atol=1e-12)
    mine.sum().backward()
    whole.sum().backward()
    assert q_all.grad.abs().max() > 0.1  # [m/rad] the obstacles are near: a gradient to match
    assert torch.allclose(q_mine.grad, q_all.grad, rtol=1e-9, atol=1e-12)
