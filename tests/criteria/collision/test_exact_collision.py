"""collision.coal: engines agree, witness-point gradients, cloud octree and mesh scenes."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from collision_scenes import grasps_near_object, shelf_boxes, shelf_cloud

from gracelang.context import Box, Context, Mesh, SceneGeometry
from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.criteria.collision.exact import ExactCollision
from gracelang.errors import BackendUnavailableError
from tests.criteria.gradcheck import assert_tangent_gradients


def _shelf_context() -> Context:
    boxes = []
    for center, half in shelf_boxes():
        T = np.eye(4)
        T[:3, 3] = center
        boxes.append(Box(T, half))
    return Context(scene=SceneGeometry(boxes=tuple(boxes)))


def _box_mesh(center: np.ndarray, half: np.ndarray) -> Mesh:
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    faces = [
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],
    ]
    return Mesh(center + signs * half, np.array(faces))


@pytest.mark.parametrize("engine", ["coal", "fcl"])
def test_witness_point_gradients_of_penetrating_and_separated_grasps(engine):
    context = _shelf_context()
    criterion = ExactCollision(engine=engine, sharpness=20.0)  # H = 1 m: every grasp counts
    T0 = grasps_near_object(12, seed=3)
    d = criterion.distances(T0, context)
    assert (d < 0).any() and (d > 0).any()  # both penetrating and separated grasps are checked
    assert_tangent_gradients(criterion, T0, context, tolerance=1e-5)


def test_coal_and_fcl_agree_on_a_shelf():
    context = _shelf_context()
    T = grasps_near_object(300, seed=4)
    d_coal = ExactCollision(engine="coal").distances(T, context)
    d_fcl = ExactCollision(engine="fcl").distances(T, context)
    assert torch.allclose(d_coal, d_fcl, atol=1e-6)


def test_mesh_scene_matches_the_same_box_as_a_primitive():
    center, half = shelf_boxes()[1]
    T_box = np.eye(4)
    T_box[:3, 3] = center
    as_box = Context(scene=SceneGeometry(boxes=(Box(T_box, half),)))
    as_mesh = Context(scene=SceneGeometry(meshes=(_box_mesh(center, half),)))
    T = grasps_near_object(100, seed=5)
    criterion = ExactCollision()
    d_box, d_mesh = criterion.distances(T, as_box), criterion.distances(T, as_mesh)
    apart = d_box > 1e-4  # a triangle mesh has no inside: compare separated grasps only
    assert apart.sum() > 10
    assert torch.allclose(d_box[apart], d_mesh[apart], atol=1e-6)
    assert (d_mesh[~apart] < criterion.settings["clearance"]).all()


def test_cloud_octree_agrees_with_the_point_boxes_within_a_voxel():
    cloud = shelf_cloud(20000, seed=0)
    context = Context(environment_points=cloud)
    T = grasps_near_object(200, seed=6)
    exact = ExactCollision(resolution=0.005)
    d_octree = exact.distances(T, context)
    d_points = BoxesCollision(approach=0.0).distances(T, context)
    # the octree's voxels reach up to one voxel diagonal beyond the points
    near = (d_points < exact.horizon - 0.01) & (d_octree < exact.horizon - 0.01)
    both = near & (d_points > 0.002)  # penetration depths mean different things for the two
    assert both.sum() > 20
    diff = d_points[both] - d_octree[both]
    assert (diff > -0.003).all() and (diff < 0.005 * np.sqrt(3) + 0.003).all()


def test_no_scene_geometry_means_clear():
    T = torch.eye(4, dtype=torch.float64)[None].requires_grad_(True)
    logit = ExactCollision().logits(T, Context())
    logit.sum().backward()
    assert logit.item() > 10 and torch.isfinite(T.grad).all()


def test_fcl_cannot_use_a_cloud_and_says_what_to_do():
    context = Context(environment_points=shelf_cloud(500, seed=1))
    with pytest.raises(BackendUnavailableError, match="coal"):
        ExactCollision(engine="fcl").logits(grasps_near_object(2, seed=0), context)


def test_octree_tiles_pruned_by_point_bounds_equal_visiting_every_tile():
    context = Context(environment_points=shelf_cloud(4000, seed=2))
    criterion = ExactCollision(resolution=0.01, sharpness=100.0)
    T = grasps_near_object(15, seed=7)
    fast = criterion.distances(T, context).numpy()
    scene = criterion._scene(context)
    engine, centers = criterion._engine, criterion._centers
    slow = np.full(len(T), criterion.horizon)
    for b, T_b in enumerate(T.numpy()):
        for k, piece in enumerate(criterion._pieces):
            T_piece = T_b.copy()
            T_piece[:3, 3] += T_b[:3, :3] @ centers[k]
            for handle, T_obj in zip(scene.handles, scene.T_world_object, strict=True):
                slow[b] = min(slow[b], engine.raw_distance(piece, T_piece, handle, T_obj)[0])
    assert (fast < criterion.horizon).sum() > 5
    assert np.allclose(fast, slow, atol=1e-9)
