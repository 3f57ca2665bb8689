"""The sphere tree bounds its cells; the culled descent keeps exactly the all-pairs screen's
pairs; collision.boxes then equals the brute-force formulation in value and gradient."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import Context
from gracelang.criteria.collision import culling, point_boxes, sphere_tree
from gracelang.criteria.collision.boxes import BoxesCollision, obstacle_points
from gracelang.geometry import se3


def _cloud(rng: np.random.Generator, n: int) -> np.ndarray:
    """Boards, a blob and scattered points (n, 3) [m] around the origin, as a scene has."""
    board = rng.uniform(-0.2, 0.2, (n // 2, 3)) * np.array([1.0, 1.0, 0.0])
    board[:, 2] = -0.06
    wall = rng.uniform(-0.2, 0.2, (n // 4, 3)) * np.array([0.0, 1.0, 1.0])
    wall[:, 0] = 0.12
    blob = rng.normal(0.0, 0.02, (n // 8, 3)) + np.array([0.0, 0.0, 0.1])
    rest = rng.uniform(-0.3, 0.3, (n - len(board) - len(wall) - len(blob), 3))
    return np.concatenate([board, wall, blob, rest])


def _grasps(seed: int, n: int) -> torch.Tensor:
    """Grasps (n, 4, 4) in all orientations near the cloud, and a few far from it."""
    gen = torch.Generator().manual_seed(seed)
    twist = torch.randn(n, 6, generator=gen, dtype=torch.float64)
    twist[:, :3] *= 0.08
    twist[:, 3:] *= 2.0
    T = se3.exp(twist)
    T[: n // 8, :3, 3] += 1.0  # nothing within reach of these
    return T


def _members(tree: sphere_tree.SphereTree, depth: int) -> list[np.ndarray]:
    """Indices of the points under every cell of levels[depth]."""
    ranges = tree.levels[depth].children.numpy().T.tolist()  # (start, count) per cell
    for level in tree.levels[depth + 1 :]:
        first, count = level.children.numpy()
        ranges = [(first[s], int(count[s : s + c].sum())) for s, c in ranges]
    return [np.arange(s, s + c) for s, c in ranges]


def test_sphere_tree_cells_bound_their_points():
    points = _cloud(np.random.default_rng(0), 4000)
    tree = sphere_tree.build(points)
    assert len(tree.levels) >= 2
    assert np.allclose(np.sort(tree.points.numpy(), axis=0), np.sort(points, axis=0))
    for depth, level in enumerate(tree.levels):
        members = _members(tree, depth)
        assert sum(len(m) for m in members) == len(points)  # the cells partition the cloud
        reps = level.spheres[:3].T.double().numpy()
        radii = level.spheres[3].double().numpy()
        for m, rep, r in zip(members, reps, radii, strict=True):
            cell = tree.points32[:, m].T.double().numpy()
            assert (np.linalg.norm(cell - rep, axis=1) <= r).all()
            assert (np.abs(cell - rep).sum(axis=1) == 0).any()  # the representative is a member


@pytest.mark.parametrize("seed", [1, 2])
def test_descent_keeps_the_pairs_of_the_all_pairs_screen(seed):
    rng = np.random.default_rng(seed)
    tree = sphere_tree.build(_cloud(rng, 3000))
    criterion = BoxesCollision(approach=float(rng.uniform(0.0, 0.1)))
    centers, halves = criterion.boxes()
    tau, H = criterion.settings["smoothing"], criterion.horizon
    T = _grasps(seed, 64).numpy()
    g, k, m = culling.near_pairs(tree, T, centers, halves, tau, H)
    # every (grasp, point) pair, screened by the same float32 distances
    B, M = len(T), tree.points32.shape[1]
    grasp, point = torch.arange(B).repeat_interleave(M), torch.arange(M).repeat(B)
    boxes = torch.from_numpy(np.stack([centers.T, halves.T])[..., None].astype(np.float32))
    frames = culling.grasp_frames(T)
    sd = culling.hand_distances(frames, grasp, torch.index_select(tree.points32, 1, point), boxes)
    hard = torch.full((B,), H, dtype=torch.float32).scatter_reduce(0, grasp, sd.amin(0), "amin")
    limit = (hard + culling.KEEP * tau).clamp(max=H) + culling.SLACK
    margin = sd - limit[grasp]
    box, pair = torch.nonzero(margin < 0).unbind(1)
    wanted = set(zip(grasp[pair].tolist(), box.tolist(), point[pair].tolist(), strict=True))
    found = set(zip(g.tolist(), k.tolist(), m.tolist(), strict=True))
    assert len(found) == len(g) and len(wanted) > 100  # no duplicates; the scene is not empty
    # only pairs within float32 rounding of the threshold may differ
    for gi, ki, mi in wanted ^ found:
        assert abs(float(margin[ki, gi * M + mi])) < 1e-6


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_criterion_matches_brute_force_in_value_and_gradient(seed):
    rng = np.random.default_rng(seed)
    cloud = _cloud(rng, 2500)
    context = Context.from_arrays(cloud[:400], environment_points=cloud[400:])
    criterion = BoxesCollision(
        opening=float(rng.uniform(0.02, 0.08)),
        padding=float(rng.uniform(0.0, 0.005)),
        approach=float(rng.uniform(0.0, 0.1)),
        smoothing=float(rng.uniform(1e-4, 2e-3)),
        clearance=float(rng.uniform(0.0, 0.01)),
    )
    T0 = _grasps(seed, 48)
    delta = torch.zeros(48, 6, dtype=torch.float64, requires_grad=True)
    fast = criterion.distances(se3.perturb(T0, delta), context)
    (grad_fast,) = torch.autograd.grad(fast.sum(), delta)
    centers, halves = criterion.boxes()
    points = torch.from_numpy(obstacle_points(context, with_object=True))
    tau, H = criterion.settings["smoothing"], criterion.horizon
    brute = point_boxes.brute_force_min(se3.perturb(T0, delta), points, centers, halves, tau, H)
    (grad_brute,) = torch.autograd.grad(brute.sum(), delta)
    exact = brute < H - point_boxes.KEEP * tau  # below the saturated band
    assert exact.sum() > 10 and (~exact).sum() > 5
    assert torch.allclose(fast[exact], brute[exact], atol=1e-9 * H, rtol=0)
    assert torch.allclose(grad_fast[exact], grad_brute[exact], atol=1e-7, rtol=1e-7)
    slack = (point_boxes.KEEP + np.log(len(points) * len(centers))) * tau
    assert ((fast[~exact] - brute[~exact]).abs() <= slack).all()
