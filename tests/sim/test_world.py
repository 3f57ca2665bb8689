"""Worlds: every built-in scene settles in place; reset is exact; clients are owned and closed."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from gracelang.scenes import builtin_scenes, load_scene
from gracelang.sim import SimError, World, build_world


@pytest.mark.parametrize("name", builtin_scenes())
def test_builtin_scene_settles_without_objects_moving(worlds, name):
    world = worlds(name)
    world.reset()
    world.settle(240)  # one more second on top of the settling done at build time
    for spec in world.scene.objects:
        moved = np.linalg.norm(world.object_pose(spec.name)[:3, 3] - spec.T_world_object[:3, 3])
        assert moved < 0.01, f"{name}: {spec.name} moved {moved * 100:.1f} cm"
    assert world.robot is not None
    assert world.robot.contacts(world.obstacle_bodies(), 0.0) == []  # home pose is clear
    world.reset()


def test_reset_restores_the_state_exactly(worlds):
    world = worlds("diner")
    world.reset()
    before = world.object_poses()
    body = world.objects["spatula"].body
    pb.resetBasePositionAndOrientation(
        body, [0.5, 0.0, 0.3], [0, 0, 0, 1], physicsClientId=world.client
    )
    world.settle(60)
    assert not np.allclose(world.object_pose("spatula"), before["spatula"])
    world.reset()
    for name, T in world.object_poses().items():
        assert pytest.approx(before[name], abs=1e-12) == T


def test_world_is_a_closeable_context_manager():
    with build_world("bowl_knife", with_robot=False) as world:
        client = world.client
        assert world.is_open and world.robot is None
    assert not world.is_open
    assert not pb.isConnected(physicsClientId=client)
    world.close()  # idempotent
    with pytest.raises(SimError, match="closed"):
        world.reset()


def test_two_worlds_are_independent():
    scene = load_scene("bowl_screwdriver")
    with World(scene, with_robot=False) as a, World(scene, with_robot=False) as b:
        assert a.client != b.client
        pb.resetBasePositionAndOrientation(
            a.objects["screwdriver"].body, [0, 0, 1], [0, 0, 0, 1], physicsClientId=a.client
        )
        assert b.object_pose("screwdriver")[2, 3] < 0.2
