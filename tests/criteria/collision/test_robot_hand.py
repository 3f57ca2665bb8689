"""The hand criteria check the context robot's gripper: its boxes, its max opening."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import Box, Context, SceneGeometry
from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.criteria.collision.exact import ExactCollision
from gracelang.errors import BackendError
from gracelang.geometry.gripper import DEFAULT, gripper_model

# In the grasp frame: on the 2F-85's open left finger, 4 cm past the Panda's fingertips and
# beside them, so clear of every Panda box.
ON_2F85_FINGER = np.array([0.0588, 0.0, 0.155])


def _context(robot: str, scene: bool) -> Context:
    if not scene:
        return Context(environment_points=ON_2F85_FINGER[None], robot=robot)
    T = np.eye(4)
    T[:3, 3] = ON_2F85_FINGER
    return Context(scene=SceneGeometry(boxes=(Box(T, np.full(3, 0.002)),)), robot=robot)


@pytest.mark.parametrize("criterion", [BoxesCollision, ExactCollision])
def test_a_point_on_the_2f85_finger_hits_it_and_not_the_panda(criterion) -> None:
    c = criterion(approach=0.0) if criterion is BoxesCollision else criterion()
    T = torch.eye(4, dtype=torch.float64)[None]
    scene = criterion is ExactCollision
    assert c.logits(T, _context("panda", scene)).item() > 0
    assert c.logits(T, _context("ur5e_2f85", scene)).item() < 0


def test_left_out_the_opening_padding_and_approach_are_the_robots() -> None:
    c = BoxesCollision()
    assert c.settings["opening"] is c.settings["padding"] is c.settings["approach"] is None
    panda = BoxesCollision(
        opening=DEFAULT.max_opening,
        padding=DEFAULT.default_padding,
        approach=DEFAULT.pregrasp_distance,
    )
    for a, b in zip(c.boxes(), panda.boxes(), strict=True):
        assert np.array_equal(a, b)
    hand = gripper_model("ur5e_2f85")
    wide = hand.box_arrays(hand.max_opening, hand.default_padding, wrist=True)
    assert np.array_equal(c.boxes(hand)[0][1:3, 0], wide[0][1:3, 0])  # the fingers, wide open


@pytest.mark.parametrize("criterion", [BoxesCollision, ExactCollision])
def test_an_opening_wider_than_the_gripper_is_a_clear_error(criterion) -> None:
    T = torch.eye(4, dtype=torch.float64)[None]
    c = criterion(opening=0.085)
    with pytest.raises(BackendError, match=r"opens \(0\.08 m\)"):
        c.logits(T, _context("panda", criterion is ExactCollision))
    assert torch.isfinite(c.logits(T, _context("ur5e_2f85", criterion is ExactCollision))).all()


def test_a_left_out_pregrasp_is_the_robots_pregrasp_distance() -> None:
    from gracelang.criteria.hand import pregrasp_distance

    for robot in ("panda", "ur5e_2f85"):
        context = Context(robot=robot)
        expected = gripper_model(robot).pregrasp_distance
        assert pregrasp_distance(None, context) == expected
        assert pregrasp_distance(0.08, context) == 0.08


# In the grasp frame: in front of the 2F-85's open fingertips, between them, where the closed
# tips reach (past the open ones, short of the closed ones).
BEFORE_2F85_TIPS = np.array([0.0, 0.0, 0.158])


@pytest.mark.parametrize("criterion", [BoxesCollision, ExactCollision])
def test_the_2f85_s_closing_sweep_must_clear_the_environment(criterion) -> None:
    c = criterion(approach=0.0) if criterion is BoxesCollision else criterion()
    T = torch.eye(4, dtype=torch.float64)[None]
    if criterion is ExactCollision:
        where = np.eye(4)
        where[:3, 3] = BEFORE_2F85_TIPS
        scene = SceneGeometry(boxes=(Box(where, np.full(3, 0.002)),))
        robot, panda = Context(scene=scene, robot="ur5e_2f85"), Context(scene=scene)
    else:
        robot = Context(environment_points=BEFORE_2F85_TIPS[None], robot="ur5e_2f85")
        panda = Context(environment_points=BEFORE_2F85_TIPS[None])
    assert c.logits(T, robot).item() < 0
    assert c.logits(T, panda).item() > 0  # 4.6 cm past the Panda's fingertips


def test_the_closing_sweep_spans_the_object_and_is_not_checked_against_it() -> None:
    """The target's own points lie between the tips: `object` checks them against the hand's
    boxes, and the sweep only against the environment."""
    c = BoxesCollision(approach=0.0, object=True)
    T = torch.eye(4, dtype=torch.float64)[None]
    normals = np.array([[0.0, 0.0, -1.0]])
    held = Context.from_arrays(BEFORE_2F85_TIPS[None], object_normals=normals, robot="ur5e_2f85")
    assert c.logits(T, held).item() > 0


def test_the_panda_s_boxes_have_no_closing_sweep() -> None:
    panda = BoxesCollision()
    assert len(panda.closing_sweep(DEFAULT)[0]) == 0
    assert len(panda.closing_sweep(gripper_model("ur5e_2f85"))[0]) == 16
