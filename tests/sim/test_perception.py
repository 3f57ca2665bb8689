"""Perception: clouds lie on the true surfaces, carry part labels, and exclude what they should."""

from __future__ import annotations

import numpy as np
import pytest

from gracelang.context import Context
from gracelang.scenes.model import CameraSpec
from gracelang.sim import perceive
from gracelang.sim.cameras import default_cameras


def object_frame(world, name, points):
    T = np.linalg.inv(world.object_pose(name))
    return points @ T[:3, :3].T + T[:3, 3]


@pytest.fixture(scope="module")
def diner(worlds):
    world = worlds("diner")
    world.reset()
    return world, perceive(world, seed=0)


def test_object_cloud_lies_on_the_true_surface(diner):
    world, perception = diner
    for name in ("spatula", "pan", "fork_1"):
        cloud = perception.object_cloud(name)
        assert len(cloud.points) > 200
        model = world.objects[name].model
        distance = model.surface_distance(object_frame(world, name, cloud.points))
        assert np.percentile(distance, 95) < 0.003, name
        assert distance.max() < 0.005, name


def test_part_labels_follow_the_object(diner):
    world, perception = diner
    cloud = perception.object_cloud("spatula")
    assert cloud.kind == "spatula"
    assert cloud.part_names == ("handle", "head")
    assert set(np.unique(cloud.part_labels)) == {0, 1}
    # In the spatula's own frame the handle lies at -x and the head at +x.
    x = object_frame(world, "spatula", cloud.points)[:, 0]
    assert x[cloud.part_labels == 0].max() < x[cloud.part_labels == 1].min() + 0.01


def test_normals_are_unit_and_follow_the_surface(diner):
    world, perception = diner
    cloud = perception.object_cloud("pan")
    assert np.linalg.norm(cloud.normals, axis=1) == pytest.approx(1.0)
    # On the pan's flat inner bottom (a disc round the body's axis) normals point straight up.
    T_object_world = np.linalg.inv(world.object_pose("pan"))
    points = object_frame(world, "pan", cloud.points)
    normals = cloud.normals @ T_object_world[:3, :3].T
    axis_x = world.objects["pan"].model.pieces[0].vertices[:, 0].mean()  # the pan's foot disc
    bottom = np.hypot(points[:, 0] - axis_x, points[:, 1]) < 0.07
    assert bottom.sum() > 100
    assert np.percentile(normals[bottom, 2], 5) > 0.95


def test_environment_excludes_target_and_robot_and_is_cropped(diner):
    world, perception = diner
    env = perception.environment_points("spatula", margin=0.2)
    obj = perception.object_cloud("spatula").points
    assert len(env) > 1000
    lo, hi = obj.min(axis=0) - 0.2, obj.max(axis=0) + 0.2
    assert np.all((env >= lo - 1e-9) & (env <= hi + 1e-9))
    # Environment points touching the spatula are the table under it, never its upper faces.
    model = world.objects["spatula"].model
    local = object_frame(world, "spatula", env)
    touching = model.surface_distance(local) < 0.002
    assert touching.any()
    assert local[touching, 2].max() < 0.004


def test_context_for_a_target(diner):
    world, perception = diner
    context = perception.context("fork_1", task="handover")
    assert isinstance(context, Context)
    assert context.object.kind == "fork" and context.task == "handover"
    assert context.T_world_base == pytest.approx(world.scene.robot.T_world_base)
    assert len(context.scene.boxes) >= 5  # table top and legs
    assert len(context.scene.meshes) == len(world.objects) - 1


def test_noise_is_seeded_and_bounded(diner):
    world, _ = diner
    noisy = [perceive(world, noise=0.002, seed=s).object_cloud("spatula") for s in (1, 1, 2)]
    assert noisy[0].points == pytest.approx(noisy[1].points)
    assert not np.array_equal(noisy[0].points, noisy[2].points)
    distance = world.objects["spatula"].model.surface_distance(
        object_frame(world, "spatula", noisy[0].points)
    )
    assert 0.001 < np.percentile(distance, 95) < 0.008


def test_camera_count_and_pose_are_configurable(diner):
    world, _ = diner
    target = world.object_pose("spatula")[:3, 3]
    two = default_cameras(world.scene, target, count=2)
    assert len(two) == 2
    assert len(perceive(world, camera_count=2).cameras) == 2
    overhead = CameraSpec(
        tuple(target + np.array([0, 0, 0.6])), tuple(target), up=(1, 0, 0), width=160, height=120
    )
    perception = perceive(world, cameras=(overhead,))
    assert perception.cameras == (overhead,)
    cloud = perception.object_cloud("spatula")
    assert np.median(cloud.normals[:, 2]) > 0.9  # seen from straight above


def test_shelf_target_is_seen_inside_the_shelf(worlds):
    world = worlds("shelf")
    world.reset()
    context = perceive(world).context("mug")
    assert set(context.object.part_names) == {"body", "handle"}
    assert len(context.object.points) > 300
    assert len(context.environment_points) > 1000


def test_a_bowl_fixture_is_scene_geometry(worlds):
    world = worlds("bowl")
    context = perceive(world).context()
    assert context.object.kind == "wooden_spoon"
    (bowl,) = context.scene.meshes  # the static bowl; the spoon itself is the target
    centre = world.scene.fixtures[1].T_world_fixture[:3, 3]
    assert np.abs(bowl.vertices[:, :2].mean(axis=0) - centre[:2]).max() < 0.01
