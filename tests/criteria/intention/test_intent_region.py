"""intention.region on a synthetic stick: handle half (y < 0) and blade half (y > 0)."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st
from intent_testkit import BOX_TO_STICK, se3_exp, stick_context, top_down_grasps

from gracelang.context import Context
from gracelang.criteria.intention import RegionIntention
from gracelang.criteria.registry import REGISTRY
from gracelang.errors import BackendError


def prob(criterion: RegionIntention, T: torch.Tensor, ctx: Context) -> np.ndarray:
    return torch.sigmoid(criterion.logits(T, ctx)).detach().numpy()


def test_registered_as_real_criterion() -> None:
    crit = REGISTRY.create("intention.region", task="use")
    assert isinstance(crit, RegionIntention)
    assert {"task", "radius", "sharpness", "gate_sharpness", "table"} <= {
        p.name for p in REGISTRY.schema("intention.region").params
    }


@pytest.mark.parametrize(
    ("task", "good_y", "bad_y"), [("use", -0.05, 0.05), ("handover", 0.05, -0.05)]
)
def test_preferred_part_high_avoided_part_low(task: str, good_y: float, bad_y: float) -> None:
    crit = RegionIntention(task=task)
    p = prob(crit, top_down_grasps(np.array([good_y, bad_y])), stick_context("knife"))
    assert p[0] > 0.99
    assert p[1] < 0.01


def test_smooth_and_monotone_across_the_boundary() -> None:
    ys = np.linspace(0.06, -0.06, 61)  # from blade to handle
    p = prob(RegionIntention(task="use"), top_down_grasps(ys), stick_context("knife"))
    assert np.all(np.diff(p) >= -1e-9)
    assert abs(p[30] - 0.5) < 0.25  # the boundary is the tie
    assert np.max(np.diff(p)) < 0.2  # no jump


def test_far_from_cloud_is_zero_with_finite_gradient() -> None:
    crit = RegionIntention(task="use")
    T = top_down_grasps(np.array([-0.05, -0.05, -0.05]), height=0.0)
    T[1, 2, 3] += BOX_TO_STICK + 0.10  # box 10 cm above the handle
    T[2, 0, 3] += 5.0  # 5 m to the side
    T.requires_grad_(True)
    logit = crit.logits(T, stick_context("knife"))
    assert logit[0] > 5
    assert logit[1] < -40 and logit[2] < -1000
    assert torch.isfinite(logit).all()
    logit.sum().backward()
    assert torch.isfinite(T.grad).all()


def test_gate_at_radius() -> None:
    """Beyond `radius` p collapses; a larger radius keeps the same grasp."""
    T = top_down_grasps(np.array([-0.05]), height=0.0)
    T[0, 2, 3] += BOX_TO_STICK + 0.04  # box bottom 4 cm above the stick's top
    ctx = stick_context("knife")
    assert prob(RegionIntention(task="use", radius=0.03), T, ctx)[0] < 1e-3
    assert prob(RegionIntention(task="use", radius=0.06), T, ctx)[0] > 0.9


def test_batched_equals_one_by_one() -> None:
    crit = RegionIntention(task="handover")
    ctx = stick_context("scissors")
    T = top_down_grasps(np.linspace(-0.08, 0.08, 7), height=0.004, yaw=0.3)
    batched = crit.logits(T, ctx)
    single = torch.cat([crit.logits(T[i : i + 1], ctx) for i in range(len(T))])
    torch.testing.assert_close(batched, single)


def test_gradient_steps_move_grasp_from_avoided_to_preferred_part() -> None:
    crit = RegionIntention(task="handover")
    ctx = stick_context("scissors")  # handover: blade half preferred, handle avoided
    T = top_down_grasps(np.array([-0.06]))  # on the handle
    p0 = prob(crit, T, ctx)[0]
    for _ in range(10):
        delta = torch.zeros(1, 6, dtype=torch.float64, requires_grad=True)
        torch.nn.functional.logsigmoid(crit.logits(T @ se3_exp(delta), ctx)).sum().backward()
        with torch.no_grad():
            step = delta.grad * torch.tensor([5e-5] * 3 + [1e-4] * 3, dtype=torch.float64)
            T = T @ se3_exp(step)
    assert p0 < 0.01
    assert prob(crit, T, ctx)[0] > 0.9
    assert T[0, 1, 3] > 0.005  # the box centre is now over the blade half


def test_auto_task_from_context_and_clear_error_without_one() -> None:
    crit = RegionIntention()  # task = "auto"
    T = top_down_grasps(np.array([0.05]))
    assert prob(crit, T, stick_context("knife", task="handover"))[0] > 0.99
    with pytest.raises(BackendError, match=r"no task was given.*task = \"handover\".*--say"):
        crit.logits(T, stick_context("knife", task=None))


def test_unknown_task_lists_the_known_ones() -> None:
    with pytest.raises(BackendError, match=r"unknown task 'place'.*handover, hold, use"):
        RegionIntention(task="place").logits(top_down_grasps(np.zeros(1)), stick_context())


def test_needs_part_labels() -> None:
    ctx = Context.from_arrays(np.zeros((5, 3)))
    with pytest.raises(BackendError, match="part labels"):
        RegionIntention(task="use").logits(top_down_grasps(np.zeros(1)), ctx)


def test_unknown_kind_uses_the_task_default_row() -> None:
    crit = RegionIntention(task="handover")  # default: anything but the handle
    p = prob(crit, top_down_grasps(np.array([0.05, -0.05])), stick_context("teapot"))
    assert p[0] > 0.99 and p[1] < 0.01


def test_part_missing_on_object_counts_as_radius_away() -> None:
    """A one-part object (all 'body') for a task that prefers the body scores high on it."""
    points, _ = stick_context().object.points, None
    ctx = Context.from_arrays(
        points,
        part_labels=np.zeros(len(points), dtype=int),
        part_names=("body",),
        object_kind="can",
    )
    assert prob(RegionIntention(task="use"), top_down_grasps(np.array([0.0])), ctx)[0] > 0.99


def test_cache_follows_a_new_object() -> None:
    crit = RegionIntention(task="use")
    ctx = stick_context("knife")
    T = top_down_grasps(np.array([-0.05]))
    before = prob(crit, T, ctx)[0]
    flipped = ctx.object.part_labels[::-1].copy()
    points = ctx.object.points[::-1].copy()
    ctx.object = Context.from_arrays(
        -points, part_labels=flipped, part_names=("handle", "blade"), object_kind="knife"
    ).object
    assert before > 0.99
    assert prob(crit, T, ctx)[0] < 0.01  # mirrored stick: handle now at y > 0


def test_cell_cull_matches_visiting_every_point(monkeypatch: pytest.MonkeyPatch) -> None:
    """Skipping far cells changes nothing: the same values and gradients as one cell per group
    (whose bound never excludes it), near and 5-20 cm off the object."""
    crit = RegionIntention(task="use")
    T = top_down_grasps(np.linspace(-0.08, 0.08, 9), height=0.003)
    T = torch.cat([T, se3_exp(torch.full((9, 6), 0.1, dtype=torch.float64)) @ T])
    results = []
    for cell in (0.01, 100.0):
        monkeypatch.setattr("gracelang.criteria.intention.parts.CELL", cell)
        T_var = T.clone().requires_grad_(True)
        logits = crit.logits(T_var, stick_context("knife"))  # a fresh context: no cached cells
        results.append((logits, *torch.autograd.grad(logits.sum(), T_var)))
    torch.testing.assert_close(results[0], results[1], rtol=1e-12, atol=1e-12)


def random_poses(rng: np.random.Generator, n: int, spread: float) -> torch.Tensor:
    """Random rigid poses: rotations from normalised Gaussian quaternions, translations ±spread."""
    q = rng.normal(size=(n, 4))
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    R = np.stack(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    ).transpose(2, 0, 1)
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, :3, :3] = R
    T[:, :3, 3] = rng.uniform(-spread, spread, (n, 3))
    return torch.as_tensor(T)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), spread=st.sampled_from([0.05, 0.2, 3.0]))
def test_any_pose_gives_finite_logits_and_gradients(seed: int, spread: float) -> None:
    T = random_poses(np.random.default_rng(seed), 16, spread).requires_grad_(True)
    logit = RegionIntention(task="handover").logits(T, stick_context("knife"))
    (grad,) = torch.autograd.grad(logit.sum(), T)
    assert torch.isfinite(logit).all() and torch.isfinite(grad).all()


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31))
def test_use_and_handover_are_mirror_images_on_a_knife(seed: int) -> None:
    """On a knife the two rows swap the parts, so a_use = -a_handover: with the gate open the
    two probabilities sum to 1 (the gate multiplies both)."""
    T = random_poses(np.random.default_rng(seed), 16, 0.05)
    ctx = stick_context("knife")
    use = RegionIntention(task="use")
    d = use.distances(T, ctx)
    p_use = torch.sigmoid(use.logits(T, ctx))
    p_handover = torch.sigmoid(RegionIntention(task="handover").logits(T, ctx))
    gate = torch.sigmoid(1000.0 * (0.03 - d.object))
    torch.testing.assert_close(p_use + p_handover, gate, rtol=1e-6, atol=1e-9)
