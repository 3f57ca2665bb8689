"""The antipodal sampler on synthetic clouds with known geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from gracelang.context import ObjectCloud
from gracelang.geometry import gripper, se3
from gracelang.sampling import AntipodalSampler, SamplingError, estimate_normals


def box_cloud(half: tuple[float, float, float], n: int = 3000, seed: int = 0) -> ObjectCloud:
    """Points on the faces of a box centred at (0.5, 0, 0.3), with outward normals."""
    rng = np.random.default_rng(seed)
    half_arr = np.asarray(half)
    axis = rng.integers(0, 3, n)
    sign = rng.choice([-1.0, 1.0], n)
    points = rng.uniform(-1, 1, (n, 3)) * half_arr
    points[np.arange(n), axis] = sign * half_arr[axis]
    normals = np.zeros((n, 3))
    normals[np.arange(n), axis] = sign
    return ObjectCloud(points + np.array([0.5, 0.0, 0.3]), normals)


def test_grasps_straddle_the_box_across_its_thin_sides() -> None:
    cloud = box_cloud((0.02, 0.02, 0.08))
    T = AntipodalSampler().sample(cloud, 64, seed=1)
    assert T.shape == (64, 4, 4) and T.dtype == torch.float64
    assert (se3.rigidity_error(T) < 1e-9).all()
    x = T[:, :3, 0]
    # closing axis along world x or y (the 4 cm sides), never along z (16 cm: too wide)
    assert (x[:, 2].abs() < 0.3).all()
    tcp = T[:, :3, 3] + gripper.TCP_OFFSET * T[:, :3, 2]
    centre = torch.tensor([0.5, 0.0, 0.3], dtype=torch.float64)
    offset = tcp - centre
    assert (offset[:, :2].abs() < 0.035).all()  # the TCP sits within the box's footprint
    assert (offset[:, 2].abs() < 0.09).all()


def test_same_seed_same_grasps_other_seed_other_grasps() -> None:
    cloud = box_cloud((0.02, 0.03, 0.05))
    sampler = AntipodalSampler()
    a, b = sampler.sample(cloud, 20, seed=7), sampler.sample(cloud, 20, seed=7)
    assert torch.equal(a, b)
    assert not torch.equal(a, sampler.sample(cloud, 20, seed=8))


def test_no_palm_inside_the_object() -> None:
    cloud = box_cloud((0.015, 0.015, 0.06))
    T = AntipodalSampler().sample(cloud, 40, seed=3)
    points = torch.as_tensor(cloud.points)
    local = se3.transform_points(se3.inverse(T)[:, None], points[None])  # (K, N, 3)
    palm = gripper.hand_boxes(gripper.MAX_OPENING)[0]
    depth = torch.as_tensor(palm.half_extents) - (local - torch.as_tensor(palm.center)).abs()
    assert not (depth > 0.002).all(-1).any()  # sparse clouds: nothing 2 mm or more inside


def test_object_too_wide_everywhere_raises() -> None:
    with pytest.raises(SamplingError, match="no antipodal grasp"):
        AntipodalSampler().sample(box_cloud((0.1, 0.1, 0.1)), 10, seed=0)


def test_estimated_normals_point_outwards_on_a_sphere() -> None:
    rng = np.random.default_rng(0)
    directions = rng.normal(size=(2000, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    normals = estimate_normals(0.05 * directions)
    assert (np.sum(normals * directions, axis=1) > 0.95).mean() > 0.98


def test_clouds_without_normals_still_sample() -> None:
    cloud = box_cloud((0.02, 0.02, 0.05))
    bare = ObjectCloud(cloud.points)
    T = AntipodalSampler().sample(bare, 16, seed=0)
    assert len(T) == 16


def _clear_all_pairs(grasps, points, centers, halves) -> torch.Tensor:
    """(K,) no point strictly inside a box of grasp k: every (grasp, point, box) at once."""
    R, t = grasps[:, :3, :3], grasps[:, :3, 3]
    local = torch.einsum("kji,kpj->kpi", R, points[None] - t[:, None])  # grasp frame
    inside = ((local[:, :, None] - centers).abs() < halves).all(-1)  # (K, N, boxes)
    return ~inside.any(dim=(1, 2))


def test_the_hand_check_is_the_all_pairs_answer() -> None:
    """The two-pass compiled hand check agrees with every (grasp, point, box) at once, on
    colliding and clear candidates alike."""
    cloud = box_cloud((0.02, 0.03, 0.05))
    points = torch.as_tensor(cloud.points)
    gen = torch.Generator().manual_seed(0)
    centre = torch.tensor([0.5, 0.0, 0.3], dtype=torch.float64)
    noise = torch.randn(400, 6, dtype=torch.float64, generator=gen) * torch.tensor(
        [0.05] * 3 + [2.0] * 3
    )
    grasps = se3.perturb(se3.exp(torch.zeros(400, 6, dtype=torch.float64)), noise)
    grasps[:, :3, 3] += centre - 0.1 * grasps[:, :3, 2]
    centers, halves = (
        torch.as_tensor(a) for a in gripper.box_arrays(gripper.MAX_OPENING, 0.0, wrist=True)
    )
    full = _clear_all_pairs(grasps, points, centers, halves)
    assert 0 < int(full.sum()) < len(full)  # both outcomes occur
    assert torch.equal(AntipodalSampler()._hand_clear(grasps, points), full)


def test_the_ray_and_span_scans_are_the_all_pairs_answers() -> None:
    """`kernels.opposite` and `kernels.spans` against the same tests on every (ray, point)
    pair at once, on a plate's cloud with rays and lines from its own points (its faces are
    thin, its sides deep)."""
    from gracelang.sampling import kernels

    cloud = box_cloud((0.05, 0.03, 0.004))
    pts = torch.as_tensor(cloud.points)
    normals = torch.nn.functional.normalize(torch.as_tensor(cloud.normals), dim=-1)
    gen = torch.Generator().manual_seed(1)
    pick = torch.randint(len(pts), (300,), generator=gen)
    p1, axis = pts[pick], -normals[pick]
    s = AntipodalSampler()
    along = axis @ pts.T - (axis * p1).sum(-1, keepdim=True)  # (m, N)
    radial2 = (pts[None] - p1[:, None]).square().sum(-1) - along**2
    hit = (along > s.min_width) & (along < s.max_width) & (radial2 < s.ray_radius**2)
    hit &= axis @ normals.T > math.cos(s.cone)
    nearest = torch.where(hit, along, torch.inf).argmin(1)
    expected = torch.where(hit.any(1), nearest, -1)
    found = kernels.opposite(
        pts.numpy(), normals.numpy(), p1.numpy(), axis.numpy(),
        s.min_width, s.max_width, s.ray_radius, math.cos(s.cone),
    )  # fmt: skip
    assert 50 < int(hit.any(1).sum()) < 300  # rays with and without an opposite point
    assert torch.equal(torch.from_numpy(found), expected)

    x = torch.nn.functional.normalize(
        torch.linalg.cross(axis, torch.randn(300, 3, generator=gen, dtype=torch.float64), dim=-1),
        dim=-1,
    )
    n1 = normals[pick]
    side = torch.linalg.cross(n1, x, dim=-1)

    def offset(u: torch.Tensor) -> torch.Tensor:
        return u @ pts.T - (u * p1).sum(-1, keepdim=True)

    along, height, beside = offset(x), offset(n1), offset(side).abs()
    r, half_finger = s.ray_radius, gripper.FINGER_WIDTH / 2
    near = (beside < r) & (height.abs() < r)
    low = torch.where(near, along, torch.inf).amin(1)
    high = torch.where(near, along, -torch.inf).amax(1)
    under = (beside < half_finger) & (along > low[:, None] - r) & (along < high[:, None] + r)
    deep = (under & (height < -s.pinch_thickness)).any(1)
    got = kernels.spans(
        pts.numpy(), p1.numpy(), n1.numpy(), x.numpy(), r, half_finger, s.pinch_thickness
    )
    assert 0 < int(deep.sum()) < 300  # lines over a thin side and over the body
    assert torch.allclose(torch.from_numpy(got[0]), low, atol=1e-15)
    assert torch.allclose(torch.from_numpy(got[1]), high, atol=1e-15)
    assert torch.equal(torch.from_numpy(got[2]), deep)


def test_a_plate_seen_from_above_is_pinched_across_its_width() -> None:
    """Only the top face of a 6 × 2.6 cm plate is seen: no ray finds an opposite contact, so
    the sampler pinches across the narrow width, onto the face, fingertips just past it."""
    rng = np.random.default_rng(0)
    points = np.column_stack(
        [rng.uniform(0.47, 0.53, 1500), rng.uniform(-0.013, 0.013, 1500), np.full(1500, 0.3)]
    )
    cloud = ObjectCloud(points, np.tile([0.0, 0.0, 1.0], (1500, 1)))
    T = AntipodalSampler().sample(cloud, 32, seed=0)
    assert len(T) == 32 and (se3.rigidity_error(T) < 1e-9).all()
    x, z = T[:, :3, 0], T[:, :3, 2]
    assert (x[:, 2].abs() < 0.05).all()  # closing in the face
    # the narrowest line: mostly across the 2.6 cm width (near the ends, across a corner)
    assert (x[:, 1].abs() > 0.9).double().mean() > 0.6
    assert (z[:, 2] < -0.98).all()  # onto the face (tilted by at most 10°)
    tips = T[:, :3, 3] + (gripper.FINGER_MOUNT + gripper.FINGER_LENGTH) * z
    assert ((tips[:, 2] < 0.3 - 0.0015) & (tips[:, 2] > 0.3 - 0.0055)).all()
    assert ((tips[:, :2] - torch.tensor([0.5, 0.0])).abs() < 0.03).all()  # over the plate


def test_rounds_grow_by_the_yield_so_far_within_a_doubling() -> None:
    from gracelang.sampling.antipodal import _next_round

    assert _next_round(50, 10, 0.0) == 100  # nothing found yet: double
    assert _next_round(50, 10, 0.5) == 40  # 10 missing at 0.5 a point: 20, twice for safety
    assert _next_round(50, 1, 0.9) == 32  # never a tiny round
    assert _next_round(50, 500, 0.1) == 100  # never more than a doubling


def test_the_default_hand_is_the_pandas_at_its_measured_depths() -> None:
    s = AntipodalSampler()
    assert s.max_width == gripper.MAX_OPENING - 0.008
    assert s.depth == (0.092, 0.104) and s.pinch_depth == (0.108, 0.111)
    assert AntipodalSampler.for_robot("panda") == s
    assert gripper.DEFAULT.grip_tip_depth == gripper.FINGERTIP_DEPTH  # parallel: no rise


@pytest.mark.parametrize("robot", ["ur5e_2f85", "xarm7_2f85"])
def test_another_gripper_grasps_between_its_own_pads(robot: str) -> None:
    s = AntipodalSampler.for_robot(robot)
    hand = gripper.gripper_model(robot)
    assert s.max_width == hand.max_opening - 0.008
    # the 2F-85's pads rise 14 mm as they close: contacts lie between the closed pads
    tip = hand.grip_tip_depth
    assert tip == pytest.approx(hand.fingertip_depth + 0.014, abs=5e-4)
    pad_back = tip - hand.pad_length
    assert pad_back < s.depth[0] < s.depth[1] < tip
    cloud = box_cloud((0.015, 0.015, 0.06))
    T = s.sample(cloud, 40, seed=3)
    local = se3.transform_points(se3.inverse(T)[:, None], torch.as_tensor(cloud.points)[None])
    between = (local[..., 0].abs() < 0.02) & (local[..., 1].abs() < 0.01)  # (K, N)
    # each grasp's contacts lie on the pads: object points between them at the pads' depths
    on_pads = between & (local[..., 2] > pad_back) & (local[..., 2] < tip)
    assert on_pads.any(-1).all()
    for box in hand.hand_boxes()[:1]:
        inside = torch.as_tensor(box.half_extents) - (local - torch.as_tensor(box.center)).abs()
        assert not (inside > 0.002).all(-1).any()
