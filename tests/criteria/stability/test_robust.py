"""Robust stability: p is the mean over the grasp's small moves; exact without them, smooth."""

from __future__ import annotations

import math

import numpy as np
import torch
from stability_testkit import box_context, good_grasp, poor_grasps, tensor

from gracelang.criteria.stability import NetStability, robust
from tests.criteria.gradcheck import assert_tangent_gradients


class DoubleNet(NetStability):
    double = True


def test_the_stencil_moves_along_each_axis_and_turns_about_the_approach() -> None:
    moves = robust.stencil(0.01, math.radians(15))
    assert moves.shape == (9, 4, 4) and torch.equal(moves[0], torch.eye(4, dtype=torch.float64))
    shifts = moves[1:7, :3, 3]
    assert torch.allclose(shifts.abs().sum(1), torch.full((6,), 0.01, dtype=torch.float64))
    assert torch.allclose(shifts.sum(0), torch.zeros(3, dtype=torch.float64))
    turns = moves[7:]
    assert torch.allclose(turns[:, :3, 3], torch.zeros(2, 3, dtype=torch.float64))
    assert torch.allclose(turns[:, 2, 2], torch.ones(2, dtype=torch.float64))  # about z
    assert float(turns[0, 1, 0]) == math.sin(math.radians(15)) == -float(turns[1, 1, 0])
    assert len(robust.stencil(0.0, 0.0)) == 1 and len(robust.stencil(0.01, 0.0)) == 7


def test_the_logit_of_the_mean_probability() -> None:
    z = torch.tensor([[3.0, -2.0, 0.5], [-40.0, -30.0, 20.0]], dtype=torch.float64)
    p = torch.sigmoid(z).mean(1)
    torch.testing.assert_close(robust.mean_probability_logit(z), torch.logit(p))


def test_without_moves_the_criterion_is_unchanged_and_with_them_it_averages() -> None:
    ctx = box_context()
    T = tensor(np.concatenate([good_grasp()[None], poor_grasps()]))
    with torch.no_grad():
        plain = NetStability().logits(T, ctx)
        zero = NetStability(shift=0.0, turn=0.0).logits(T, ctx)
        averaged = NetStability(shift=0.01, turn=math.radians(15)).logits(T, ctx)
        each = NetStability().logits(robust.moved(T, robust.stencil(0.01, math.radians(15))), ctx)
    assert torch.equal(plain, zero)
    expected = torch.logit(torch.sigmoid(each.reshape(len(T), 9)).mean(1))
    torch.testing.assert_close(averaged, expected, rtol=1e-5, atol=1e-5)


def test_a_grasp_at_the_edge_of_the_object_loses_more_than_one_across_its_middle() -> None:
    """Moved 1 cm, a grasp across the box's middle still holds; one at its end does not."""
    ctx = box_context()
    middle = tensor(good_grasp()[None])
    edge = middle.clone()
    edge[:, :3, 3] += edge[:, :3, 1] * 0.03  # along the jaws' width axis, towards the end
    with torch.no_grad():
        p = {
            name: (
                float(torch.sigmoid(NetStability().logits(T, ctx))),
                float(torch.sigmoid(NetStability(shift=0.01, turn=0.26).logits(T, ctx))),
            )
            for name, T in (("middle", middle), ("edge", edge))
        }
    assert p["middle"][0] - p["middle"][1] < p["edge"][0] - p["edge"][1]


def test_robust_gradients_match_central_differences() -> None:
    """eps 1e-7: nine poses a grasp make it likelier that one sits within 1e-6 of a change of
    the selected points (piecewise constant), where central differences jump."""
    ctx = box_context()
    T = tensor(np.concatenate([good_grasp()[None], poor_grasps()]))
    assert_tangent_gradients(DoubleNet(shift=0.01, turn=math.radians(15)), T, ctx, eps=1e-7)
