"""stability.net: shipped weights load safely, deterministic sampling, behaviour, gradients."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gradients import ascend_log_p
from stability_testkit import box_context, good_grasp, poor_grasps, poor_start, tensor

from gracelang.criteria.stability import NetStability
from gracelang.criteria.stability.features import (
    REGION_CENTER,
    contact_gate,
    nearest_and_indices,
    nearest_indices,
    object_pool,
    region_center,
    select_in_grasp_frame,
)
from gracelang.criteria.stability.model import CHUNK
from gracelang.criteria.stability.weights import SHIPPED, card_path, load_network
from gracelang.errors import BackendError
from gracelang.geometry.gripper import DEFAULT, gripper_model
from gracelang.geometry.se3 import perturb


class DoubleNet(NetStability):
    """The same criterion computed in float64: the reference for the float32 one."""

    double = True


def probabilities(criterion, T, context) -> np.ndarray:
    with torch.no_grad():
        return torch.sigmoid(criterion.logits(tensor(T), context)).numpy()


def test_shipped_weights_are_small_plain_tensors():
    assert SHIPPED.stat().st_size < 3_000_000
    state = torch.load(SHIPPED, weights_only=True)  # refuses anything but tensors and containers
    assert all(isinstance(v, torch.Tensor) for v in state.values())
    assert card_path(SHIPPED).exists()
    assert not any(p.requires_grad for p in load_network().parameters())


def test_bad_weights_path_is_a_backend_error(tmp_path):
    class Missing(NetStability):
        weights = str(tmp_path / "none.pt")

    with pytest.raises(BackendError, match="cannot load weights"):
        Missing().logits(tensor(good_grasp()), box_context())


def assert_world_path_matches(T: torch.Tensor, points: int) -> None:
    """`forward_world` (world-frame pool, folded first layer) equals `forward` on the selected
    points in the grasp frame."""
    model = load_network(double=True)
    pool_p, pool_n = object_pool(box_context(), points, 0, "test")
    index = nearest_indices(T, pool_p, points)
    p, n = select_in_grasp_frame(T, pool_p, pool_n, points)
    world = model.forward_world(T, torch.cat((pool_p, pool_n), 1), index)
    torch.testing.assert_close(world, model(p, n))


def test_world_frame_path_equals_the_grasp_frame_forward():
    assert_world_path_matches(tensor(np.concatenate([good_grasp()[None], poor_grasps()])), 512)


def test_world_frame_slices_equal_the_grasp_frame_forward():
    """More grasps than one slice (`CHUNK`), with a shorter last slice."""
    delta = 0.01 * torch.randn(CHUNK + 9, 6, generator=torch.Generator().manual_seed(0))
    assert_world_path_matches(
        perturb(tensor(good_grasp()).expand(CHUNK + 9, 4, 4), delta.double()), 256
    )


def test_nearest_indices_are_the_k_nearest_to_the_closing_region():
    ctx = box_context()
    T = tensor(np.concatenate([good_grasp()[None], poor_grasps()]))
    pool_p, _ = object_pool(ctx, 300, 0, "test")
    index = nearest_indices(T, pool_p, 300)
    centre = T[:, :3, 3] + T[:, :3, :3] @ REGION_CENTER  # (B, 3) world
    order = torch.cdist(centre, pool_p).argsort(1)[:, :300]
    assert index.shape == (len(T), 300)
    for row, expected in zip(index, order, strict=True):
        assert set(row.tolist()) == set(expected.tolist())


def test_good_grasp_beats_poor_grasps():
    ctx = box_context()
    crit = NetStability()
    good = probabilities(crit, good_grasp(), ctx)[0]
    poor = probabilities(crit, poor_grasps(), ctx)
    assert good > 0.5
    assert (poor < good).all()


def test_sampling_is_deterministic_for_a_seed():
    T = np.concatenate([good_grasp()[None], poor_grasps()])
    dense = box_context(n=5000)  # more points than the pool, so the seed matters
    a = probabilities(NetStability(seed=3), T, dense)
    b = probabilities(NetStability(seed=3), T, box_context(n=5000))
    np.testing.assert_array_equal(a, b)
    single = np.array([probabilities(NetStability(seed=3), t, dense)[0] for t in T])
    np.testing.assert_allclose(a, single, rtol=1e-5, atol=1e-6)


def test_temperature_divides_the_networks_logit_and_the_contact_gate_stays():
    """logit = logit_and(net / temperature, gate): recovering net from the logit and the gate
    gives net / 4 at temperature 4."""
    ctx = box_context()
    T = tensor(np.concatenate([good_grasp()[None], poor_grasps()]))
    pool_p, _ = object_pool(ctx, 512, 0, "test")
    _, nearest = nearest_and_indices(T, pool_p, 512)
    gate = torch.sigmoid(contact_gate(T, pool_p, nearest))
    with torch.no_grad():
        base, warm = (torch.sigmoid(DoubleNet(temperature=t).logits(T, ctx)) for t in (1.0, 4.0))
    near = gate > 0.5
    assert near.any()
    net_base, net_warm = (torch.logit(p[near] / gate[near]) for p in (base, warm))
    torch.testing.assert_close(net_warm, net_base / 4.0, rtol=1e-6, atol=1e-6)


def test_a_grasp_far_from_the_object_is_not_stable():
    """The network alone extrapolates off the object; the contact gate closes it."""
    ctx = box_context()
    far = tensor(good_grasp()[None]).clone()
    far[:, :3, 3] += torch.tensor([0.5, 0.3, 0.2], dtype=torch.float64)
    with torch.no_grad():
        p_far = torch.sigmoid(NetStability().logits(far, ctx))
        p_good = torch.sigmoid(NetStability().logits(tensor(good_grasp()[None]), ctx))
    assert float(p_far) < 1e-6 < 0.5 < float(p_good)


def test_float32_gradients_agree_with_float64():
    ctx = box_context()
    T = tensor(np.stack([good_grasp(), poor_grasps()[2]])).requires_grad_(True)
    (g32,) = torch.autograd.grad(NetStability().logits(T, ctx).sum(), T)
    (g64,) = torch.autograd.grad(DoubleNet().logits(T, ctx).sum(), T)
    torch.testing.assert_close(g32, g64, rtol=1e-3, atol=1e-3 * float(g64.abs().max()))


def test_gradient_steps_on_log_p_raise_p():
    ctx = box_context()
    crit = NetStability()
    T0 = tensor(poor_start())
    T = ascend_log_p(crit, T0, ctx, steps=10, lr=0.002, rot_lr=0.03)
    before, after = probabilities(crit, T0.numpy(), ctx), probabilities(crit, T.numpy(), ctx)
    assert before[0] < 0.5
    assert after[0] > before[0] + 0.3


def test_a_linkage_looks_between_its_pads_closed_and_the_panda_where_it_always_did() -> None:
    """Both classifiers look for points round the closing region's centre; a linkage's pads
    rise as they close, and they hold an object closed onto it: the centre is theirs there."""
    hand = gripper_model("ur5e_2f85")
    centre = region_center(hand)
    closed_tips = hand.fingertip_at(hand.min_opening)
    assert float(centre[2]) == pytest.approx(closed_tips - hand.pad_length / 2)
    assert float(centre[2]) > hand.closing_region().center[2] + 0.01  # above the open pads
    assert torch.equal(region_center(DEFAULT), REGION_CENTER)
    assert float(REGION_CENTER[2]) == DEFAULT.closing_region().center[2]  # open or closed
