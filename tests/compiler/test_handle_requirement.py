"""The requirement of rules/handover_safe.grace keeps the fingers off a knife's or scissors'
handle: on grasps sampled all over the object, none that meets it has a handle point within
2 mm of the contact region between the finger pads, and most grasps clear of the handle meet it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from gracelang.compiler import analyze_file
from gracelang.context import Context, ObjectCloud
from gracelang.lang.conditions import Situation

RULES = Path(__file__).parents[2] / "rules"


def cloud_of(kind: str, seed: int) -> ObjectCloud:
    trimesh = pytest.importorskip("trimesh")
    from gracelang.scenes.objects import make_object

    obj = make_object(kind)
    points, faces = trimesh.sample.sample_surface_even(obj.mesh, 1500, seed=seed)
    placed = points + np.array([0.5, 0.0, 0.4])
    normals = obj.mesh.face_normals[faces]
    return ObjectCloud(placed, normals, obj.face_labels[faces], obj.part_names, kind)


@pytest.mark.parametrize("kind", ["knife", "scissors"])
def test_no_grasp_meeting_the_requirement_touches_the_handle(kind: str) -> None:
    from gracelang.criteria.intention.contact import grasped_part_counts
    from gracelang.criteria.registry import REGISTRY
    from gracelang.sampling.antipodal import AntipodalSampler

    spec = analyze_file(RULES / "handover_safe.grace").raise_for_errors()
    (requirement,) = spec.specialize(Situation("handover", kind)).requirements
    assert spec.specialize(Situation("handover", "mug")).requirements == ()
    cloud = cloud_of(kind, seed=3)
    grasps = AntipodalSampler().sample(cloud, 1000, 3)
    backend = REGISTRY.create(requirement.backend, **requirement.params)
    with torch.no_grad():
        p = torch.sigmoid(backend.logits(grasps, Context(object=cloud))).numpy()
    met = p > requirement.threshold
    handle = cloud.part_names.index("handle")
    near_handle = grasped_part_counts(grasps, cloud, margin=0.002)[:, handle] > 0
    clear = grasped_part_counts(grasps, cloud)[:, handle] == 0
    assert not (met & near_handle).any()
    assert (met & clear).sum() > 0.8 * clear.sum()
    assert ((p > 0.5) & near_handle).any()  # without the threshold the region alone would not do
