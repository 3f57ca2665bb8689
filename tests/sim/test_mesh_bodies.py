"""A user's mesh and URDF objects in the world: cache, parts, perception, intention."""

from __future__ import annotations

import time

import numpy as np
import pybullet as pb
import pytest
import torch

from gracelang.compiler import compile_source
from gracelang.errors import BackendError
from gracelang.scenes.mesh_shapes import make_shape, write_shape_scene
from gracelang.sim import build_world, decompose, perceive

URDF = """<?xml version="1.0"?>
<robot name="hammer">
  <link name="handle">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.2"/>
      <inertia ixx="5e-4" ixy="0" ixz="0" iyy="5e-4" iyz="0" izz="5e-4"/></inertial>
    <collision><origin xyz="0 0 0.015"/><geometry><box size="0.2 0.03 0.03"/></geometry></collision>
  </link>
  <link name="head">
    <inertial><mass value="0.2"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="2e-4"/></inertial>
    <collision><geometry><box size="0.04 0.1 0.04"/></geometry></collision>
  </link>
  <joint name="fix" type="fixed"><parent link="handle"/><child link="head"/>
    <origin xyz="0.12 0 0.02"/></joint>
</robot>
"""


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(decompose.CACHE_ENV, str(tmp_path / "cache"))
    decompose.mesh_model.cache_clear()
    return tmp_path / "cache"


def test_a_concave_mesh_is_decomposed_once_then_read_from_the_cache(tmp_path, cache, monkeypatch):
    scene = write_shape_scene(make_shape(11, 0), tmp_path)  # an L-shape: two pieces
    with build_world(scene, with_robot=False) as world:
        assert len(world.objects["target"].model.pieces) >= 2
    assert len(list(cache.glob("vhacd/*.npz"))) == 1
    decompose.mesh_model.cache_clear()

    def no_vhacd(*args, **kwargs):
        raise AssertionError("VHACD ran although the decomposition is cached")

    monkeypatch.setattr(pb, "vhacd", no_vhacd)
    start = time.perf_counter()
    with build_world(scene, with_robot=False) as world:
        assert len(world.objects["target"].model.pieces) >= 2
    assert time.perf_counter() - start < 2.0


def test_part_boxes_label_the_perceived_cloud(tmp_path, cache):
    shape = make_shape(18, 0)  # hammer: handle and head boxes; convex pieces need no VHACD
    with build_world(write_shape_scene(shape, tmp_path), with_robot=False) as world:
        cloud = perceive(world, target="target").context("target").object
    assert cloud.part_names[:2] == ("handle", "head") and cloud.kind == "hammer"
    counts = np.bincount(cloud.part_labels, minlength=len(cloud.part_names))
    assert counts[0] > 50 and counts[1] > 50
    assert np.allclose(np.linalg.norm(cloud.normals, axis=1), 1.0)
    # the head's points are the far end of the object along its x axis
    T = world.scene.object("target").T_world_object
    x = (cloud.points - T[:3, 3]) @ T[:3, 0]
    assert x[cloud.part_labels == 1].min() > x[cloud.part_labels == 0].max() - 0.02


def test_a_urdf_object_has_its_links_as_parts(tmp_path, cache):
    (tmp_path / "hammer.urdf").write_text(URDF)
    (tmp_path / "s.toml").write_text(
        '[scene]\ntargets = ["h"]\nfloor_z = -0.75\n[[fixture]]\ntype = "table"\n'
        'position = [0.6, 0, 0]\nsize = [0.7, 1.0]\n[[object]]\nname = "h"\n'
        'urdf = "hammer.urdf"\nposition = [0.5, 0.1, 0.0]\nyaw = 0.5\n'
    )
    with build_world(tmp_path / "s.toml", with_robot=False) as world:
        T = world.object_pose("h")
        cloud = perceive(world, target="h").context("h").object
    assert np.allclose(T[:3, 3], [0.5, 0.1, 0.0], atol=0.005)
    assert cloud.part_names == ("handle", "head")
    assert (np.bincount(cloud.part_labels) > 50).all()


def test_intention_on_an_object_without_parts_names_it_and_the_fix(tmp_path, cache):
    shape = make_shape(0, 0)  # a plain box, no parts
    with build_world(write_shape_scene(shape, tmp_path), with_robot=False) as world:
        context = perceive(world, target="target").context("target", task="handover")
    assert context.object.part_labels is None
    hierarchy = compile_source('criterion h = intention.region(task = "handover")\npriority 1: h\n')
    with pytest.raises(
        BackendError, match=r"object 'target' \(mesh .*box\.obj\).*\[\[object\.part\]\]"
    ):
        hierarchy.utility(torch.eye(4).unsqueeze(0).double(), context)


@pytest.mark.slow
def test_the_panda_lifts_a_mesh_object_by_a_top_down_grasp(tmp_path, cache):
    from gracelang.geometry.gripper import TCP_OFFSET
    from gracelang.sim import execute_grasp

    shape = make_shape(2, 0)  # an upright cylinder, 4-7 cm across
    with build_world(write_shape_scene(shape, tmp_path)) as world:
        T_object = world.object_pose("target")
        height = shape.mesh.extents[2]
        T = np.eye(4)
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # approach straight down, close along x
        T[:3, 3] = T_object[:3, 3] + [0, 0, height - 0.02 + TCP_OFFSET]
        outcome = execute_grasp(world, T, "target")
    assert outcome.success, outcome.detail
