"""Context.from_arrays: scene geometry from plain arrays, and clear errors for bad arrays."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.context import Context, ContextError
from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.criteria.collision.exact import ExactCollision
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.errors import BackendError
from gracelang.geometry.gripper import DEFAULT_PADDING, FINGER_LENGTH, FINGER_MOUNT


def test_scene_from_arrays_feeds_the_exact_criterion():
    T_box = np.eye(4)
    T_box[:3, 3] = [0.0, 0.0, 0.2]
    tet = (
        np.array([[0, 0, 1.0], [0.1, 0, 1.0], [0, 0.1, 1.0], [0, 0, 1.1]]),
        np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]),
    )
    context = Context.from_arrays(scene_boxes=[(T_box, [0.05, 0.05, 0.05])], scene_meshes=[tet])
    assert len(context.scene.boxes) == 1 and len(context.scene.meshes) == 1
    T = torch.eye(4, dtype=torch.float64)[None]
    d = ExactCollision(sharpness=5.0).distances(T, context)
    # the fingertips (mount + length + padding along z) are the closest part to the box bottom
    tip = FINGER_MOUNT + FINGER_LENGTH + DEFAULT_PADDING
    assert abs(d.item() - (0.15 - tip)) < 1e-6


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"environment_points": np.zeros((4, 2))}, "shape"),
        ({"environment_points": np.array([[0.0, np.inf, 0.0]])}, "NaN or inf"),
        ({"T_world_base": np.diag([2.0, 1.0, 1.0, 1.0])}, "rigid"),
        ({"scene_boxes": [(np.eye(4), [0.1, -0.1, 0.1])]}, "positive"),
        ({"scene_meshes": [(np.zeros((3, 3)), np.array([[0, 1, 5]]))]}, "out of range"),
        ({"object_points": np.zeros((0, 3))}, "no points"),
    ],
)
def test_bad_arrays_are_refused_with_a_reason(kwargs, message):
    with pytest.raises(ContextError, match=message):
        Context.from_arrays(**kwargs)


def test_unknown_robot_is_a_clear_error():
    T = torch.eye(4, dtype=torch.float64)[None]
    with pytest.raises(BackendError, match=r"execution\.reach: unknown robot 'ur5'"):
        ReachCriterion().logits(T, Context.from_arrays(robot="ur5"))


def test_an_empty_batch_gives_empty_logits():
    context = Context.from_arrays(environment_points=np.random.default_rng(0).random((50, 3)))
    T = torch.zeros(0, 4, 4, dtype=torch.float64)
    for criterion in (ReachCriterion(), BoxesCollision(), ExactCollision()):
        assert criterion.logits(T, context).shape == (0,)
