"""collision.boxes: brute-force agreement, geometry sanity, bad input."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from collision_scenes import grasps_near_object, shelf_cloud

from gracelang.context import Context
from gracelang.criteria.collision import point_boxes
from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.errors import BackendError


@pytest.fixture(scope="module")
def shelf_context() -> Context:
    return Context(environment_points=shelf_cloud(20000, seed=0))


def _brute(criterion: BoxesCollision, T: torch.Tensor, context: Context) -> torch.Tensor:
    s = criterion.settings
    centers, halves = criterion.boxes()
    points = torch.from_numpy(context.environment_points)
    return point_boxes.brute_force_min(
        T, points, centers, halves, s["smoothing"], criterion.horizon
    )


def test_culled_distance_equals_brute_force(shelf_context):
    criterion = BoxesCollision(approach=0.0)  # the brute force below uses the static boxes
    T = grasps_near_object(60, seed=1)
    fast = criterion.distances(T, shelf_context)
    brute = _brute(criterion, T, shelf_context)
    H, tau = criterion.horizon, criterion.settings["smoothing"]
    exact = brute < H - point_boxes.KEEP * tau
    assert exact.sum() > 20  # the scene does put many grasps close to the boards
    assert torch.allclose(fast[exact], brute[exact], atol=1e-9)
    # near the horizon both are saturated: within (KEEP + ln N)·τ of H
    slack = (point_boxes.KEEP + np.log(3 * 20000)) * tau
    assert ((fast[~exact] - brute[~exact]).abs() <= slack).all()


def test_logits_sign_matches_geometry():
    # one point between the fingers is free; one inside the palm is a collision
    T = torch.eye(4, dtype=torch.float64)[None].repeat(2, 1, 1)
    T[1, :3, 3] = torch.tensor([0.0, 0.0, 0.07])  # 7 cm higher: the point is now in the palm
    ctx = Context(environment_points=np.array([[0.0, 0.0, 0.09]]))
    logits = BoxesCollision().logits(T, ctx)
    assert logits[0] > 0 > logits[1]


def test_approach_sweeps_the_boxes_back_along_the_approach_axis():
    # a point 4 cm behind the palm: hit on the way in from a 5 cm pre-grasp, clear of the grasp
    T = torch.eye(4, dtype=torch.float64)[None]
    ctx = Context(environment_points=np.array([[0.0, 0.0, -0.04 - 0.026]]))
    assert BoxesCollision(approach=0.0).logits(T, ctx) > 0
    assert BoxesCollision(approach=0.05).logits(T, ctx) < 0


def test_the_target_object_counts_as_an_obstacle_unless_between_the_pads():
    T = torch.eye(4, dtype=torch.float64)[None].repeat(2, 1, 1)
    T[1, :3, 3] = torch.tensor([0.0, 0.0, 0.07])  # the object point now sits in the palm
    ctx = Context.from_arrays(np.array([[0.0, 0.0, 0.09]]))  # object only, no environment
    hits = BoxesCollision().logits(T, ctx)
    assert hits[0] > 0 > hits[1]  # between the finger pads is free; in the palm is a hit
    assert (BoxesCollision(object=False).logits(T, ctx) > 0).all()


def test_empty_cloud_is_clear_and_nan_cloud_is_refused():
    T = torch.eye(4, dtype=torch.float64)[None].requires_grad_(True)
    criterion = BoxesCollision()
    logit = criterion.logits(T, Context(environment_points=np.zeros((0, 3))))
    assert logit.item() > 10
    logit.sum().backward()
    assert torch.isfinite(T.grad).all()
    with pytest.raises(Exception, match="NaN"):
        Context(environment_points=np.array([[0.0, np.nan, 0.0]]))


def test_non_rigid_grasp_is_a_clear_error(shelf_context):
    T = torch.eye(4, dtype=torch.float64)[None].repeat(3, 1, 1)
    T[2, :3, :3] *= 2.0
    with pytest.raises(BackendError, match="not rigid"):
        BoxesCollision().logits(T, shelf_context)
