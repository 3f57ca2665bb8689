"""stability.antipodal: behaviour on a box, friction, determinism, gradient ascent."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gradients import ascend_log_p
from stability_testkit import (
    box_cloud,
    box_context,
    good_grasp,
    grasp,
    poor_grasps,
    poor_start,
    tensor,
)

from gracelang.context import Context
from gracelang.criteria.registry import REGISTRY
from gracelang.criteria.stability import AntipodalStability
from gracelang.errors import BackendError


def probabilities(criterion, T, context) -> np.ndarray:
    with torch.no_grad():
        return torch.sigmoid(criterion.logits(tensor(T), context)).numpy()


def test_registered_with_the_original_schema_kept():
    cls = REGISTRY.get("stability.antipodal")
    names = [p.name for p in cls.params]
    assert names[:3] == ["friction", "sharpness", "points"]
    assert {"threshold", "seed"} <= set(names)


def test_good_grasp_beats_every_poor_grasp():
    ctx = box_context()
    crit = AntipodalStability()
    good = probabilities(crit, good_grasp(), ctx)
    poor = probabilities(crit, poor_grasps(), ctx)
    assert good[0] > 0.5
    assert (poor < 0.5).all()


def test_terms_name_what_is_wrong():
    ctx = box_context()
    terms = AntipodalStability().terms(tensor(poor_grasps()), ctx)
    assert terms["fill"][0] < 0.1  # beside the box: nothing between the fingers
    assert terms["fill"][1] > 0.9  # across the 8 cm depth: object there, but the fingers hit it
    assert terms["collision"][1] > 0.5


def test_friction_widens_the_cone():
    ctx = box_context()
    tilt = np.radians(30)  # closing 30° off the face normal, in the xz plane
    closing = [np.cos(tilt), 0.0, np.sin(tilt)]
    T = grasp([0.0, 0.0, 0.03], [np.sin(tilt), 0.0, -np.cos(tilt)], closing)
    low = probabilities(AntipodalStability(friction=0.2), T, ctx)[0]  # cone 11°
    high = probabilities(AntipodalStability(friction=1.0), T, ctx)[0]  # cone 45°
    assert high > low


def test_deterministic_and_batch_independent():
    ctx = box_context()
    crit = AntipodalStability()
    T = np.concatenate([good_grasp()[None], poor_grasps()])
    batched = probabilities(crit, T, ctx)
    single = np.array([probabilities(crit, t, ctx)[0] for t in T])
    np.testing.assert_allclose(batched, single, atol=1e-12)
    np.testing.assert_array_equal(batched, probabilities(crit, T, box_context()))


def test_needs_normals():
    points, _ = box_cloud()
    with pytest.raises(BackendError, match="normals"):
        AntipodalStability().logits(tensor(good_grasp()), Context.from_arrays(points))


def test_empty_batch():
    out = AntipodalStability().logits(torch.zeros(0, 4, 4, dtype=torch.float64), box_context())
    assert out.shape == (0,)


def test_gradient_steps_on_log_p_raise_p():
    ctx = box_context()
    crit = AntipodalStability()
    T0 = tensor(poor_start())
    T = ascend_log_p(crit, T0, ctx, steps=10, lr=0.002, rot_lr=0.03)
    before, after = probabilities(crit, T0.numpy(), ctx), probabilities(crit, T.numpy(), ctx)
    assert before[0] < 0.5
    assert after[0] > before[0] + 0.3


def test_the_terms_model_the_context_robots_gripper():
    """A 2 cm slab 14 cm along the approach is between the 2F-85's pads, which reach deeper
    than the Panda's fingers: fill and opposition hold for the UR5e's gripper only."""
    rng = np.random.default_rng(0)
    faces = rng.uniform([-1, -0.008, 0.128], [1, 0.008, 0.152], size=(600, 3))
    faces[:, 0] = np.where(faces[:, 0] > 0, 0.01, -0.01)
    normals = np.zeros_like(faces)
    normals[:, 0] = np.sign(faces[:, 0])
    T = torch.eye(4, dtype=torch.float64)[None]
    crit = AntipodalStability()
    terms = {}
    for robot in ("panda", "ur5e_2f85"):
        context = Context.from_arrays(faces, object_normals=normals, robot=robot)
        with torch.no_grad():
            terms[robot] = {k: float(v[0]) for k, v in crit.terms(T, context).items()}
    assert terms["ur5e_2f85"]["fill"] > 0.9 and terms["ur5e_2f85"]["opposition"] > 0.5
    assert terms["panda"]["fill"] < 0.1
