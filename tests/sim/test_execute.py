"""Arm execution: reference grasps succeed, bad ones fail with the right category, and trials are
deterministic and isolated. The grasp-frame test checks the Panda hand's frame on a box."""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from gracelang.scenes import parse_scene
from gracelang.sim import (
    GRASP_FAILURE,
    ROBOT_ERROR,
    SIM_ERROR,
    SUCCESS,
    World,
    execute_grasp,
    execute_grasps,
    reference_grasps,
)
from gracelang.sim import execute as execute_module
from gracelang.sim.handgrasps import REFERENCE_GRASPS, topdown_in_world
from gracelang.sim.robot import FINGER_LINKS


def spatula_grasp(world):
    return reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]


def test_reference_grasp_on_the_diner_spatula_succeeds(worlds):
    world = worlds("diner")
    outcome = execute_grasp(world, spatula_grasp(world), "spatula")
    assert outcome.success and outcome.category == SUCCESS, outcome.detail
    assert {"ik", "plan", "approach", "close_lift", "total"} <= set(outcome.timings)


def test_grasp_through_the_table_fails_as_collision(worlds):
    world = worlds("diner")
    G = spatula_grasp(world)
    G[2, 3] -= 0.03  # fingertips 2 cm into the table
    outcome = execute_grasp(world, G, "spatula")
    assert outcome.category == GRASP_FAILURE
    assert "collision" in outcome.detail


def test_unreachable_grasp_is_a_robot_error(worlds):
    world = worlds("diner")
    G = spatula_grasp(world)
    G[0, 3] += 2.0  # two metres beyond the table
    outcome = execute_grasp(world, G, "spatula")
    assert outcome.category == ROBOT_ERROR
    assert "IK" in outcome.detail


def test_grasp_beside_the_object_is_a_drop(worlds):
    world = worlds("diner")
    G = spatula_grasp(world)
    G[:3, 3] += G[:3, 1] * 0.06  # 6 cm sideways along the handle's width: closes on air... or table
    G[:3, 3] += G[:3, 0] * 0.1
    outcome = execute_grasp(world, G, "spatula")
    assert not outcome.success
    assert outcome.category == GRASP_FAILURE


def test_same_world_seed_and_grasp_give_the_same_outcome(worlds):
    world = worlds("diner")
    G = spatula_grasp(world)
    results = []
    for _ in range(2):
        outcome = execute_grasp(world, G, "spatula", seed=3, keep_final_state=True)
        results.append(
            (outcome.success, outcome.category, outcome.detail, world.object_pose("spatula"))
        )
    assert results[0][:3] == results[1][:3]
    assert results[0][3] == pytest.approx(results[1][3], abs=1e-9)
    world.reset()
    # a second world built from the same scene (as another process would) agrees exactly
    with World(world.scene, seed=world.seed) as twin:
        again = execute_grasp(twin, G, "spatula", seed=3, keep_final_state=True)
        assert (again.success, again.category, again.detail) == results[0][:3]
        assert twin.object_pose("spatula") == pytest.approx(results[0][3], abs=1e-9)


def test_a_pybullet_failure_does_not_take_down_the_batch(worlds, monkeypatch):
    world = worlds("diner")
    real = execute_module._run
    calls = []

    def flaky(trial, T):
        calls.append(1)
        if len(calls) == 1:
            raise pb.error("simulated solver failure")
        return real(trial, T)

    monkeypatch.setattr(execute_module, "_run", flaky)
    outcomes = execute_grasps(world, np.stack([spatula_grasp(world)] * 2), "spatula")
    assert outcomes[0].category == SIM_ERROR and "simulated" in outcomes[0].detail
    assert outcomes[1].success, outcomes[1].detail


BOX_ON_TABLE = {
    "scene": {"name": "box_on_table", "targets": ["block"], "floor_z": -0.75},
    "fixture": [{"type": "table", "position": [0.6, 0.0, 0.0], "size": [0.6, 0.8]}],
    "object": [
        {
            "name": "block",
            "kind": "box",
            "position": [0.5, 0.0, 0.0],
            "params": {"size_x": 0.04, "size_y": 0.1, "size_z": 0.04},
        }
    ],
}


def test_fingers_close_along_grasp_x_on_a_box():
    """T_world_panda_hand = T_world_grasp · Rz(-π/2) (docs/architecture.md); closing along +x."""
    with World(parse_scene(BOX_ON_TABLE, "test:box_on_table")) as world:
        T_object = world.object_pose("block")
        # Closing along the block's 4 cm side; along its 10 cm side the hand could not close.
        G = topdown_in_world(T_object, (0, 0, 0.02), (1, 0, 0))
        wrong = topdown_in_world(T_object, (0, 0, 0.02), (0, 1, 0))
        assert not execute_grasp(world, wrong, "block").success
        outcome = execute_grasp(world, G, "block", keep_final_state=True)
        assert outcome.success, outcome.detail
        robot = world.robot
        T_grasp_world = np.linalg.inv(robot.grasp_pose())
        tips = []
        for link in FINGER_LINKS:
            state = pb.getLinkState(robot.body, link, physicsClientId=world.client)
            tips.append(T_grasp_world[:3, :3] @ state[4] + T_grasp_world[:3, 3])
        separation = tips[0] - tips[1]
        # The finger links sit on the grasp frame's x axis, ~4 cm apart (the block's width).
        assert abs(separation[0]) == pytest.approx(0.04, abs=0.006)
        assert abs(separation[1]) < 0.003 and abs(separation[2]) < 0.003
        assert robot.opening() == pytest.approx(0.04, abs=0.004)


@pytest.mark.slow
@pytest.mark.parametrize(("scene", "target"), sorted(REFERENCE_GRASPS))
def test_every_reference_grasp_succeeds(worlds, scene, target):
    world = worlds(scene)
    for G in reference_grasps(scene, target, world.object_pose(target)):
        outcome = execute_grasp(world, G, target)
        assert outcome.success, f"{scene}/{target}: {outcome.detail}"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("target", "point"), [("fork", (0.04, 0, 0.006)), ("scissors", (0.05, 0, 0.006))]
)
def test_blocked_head_cannot_be_grasped(worlds, target, point):
    world = worlds("diner_blocked")
    G = topdown_in_world(world.object_pose(target), point, (0, 1, 0))
    outcome = execute_grasp(world, G, target)
    assert outcome.category == GRASP_FAILURE and "collision" in outcome.detail


def test_unknown_target_and_robotless_world_are_clear_errors(worlds):
    from gracelang.sim import SimError, build_world

    world = worlds("diner")
    with pytest.raises(SimError, match=r"no object 'teapot'.*spatula"):
        execute_grasp(world, np.eye(4), "teapot")
    with build_world("bowl_knife", with_robot=False) as bare, pytest.raises(SimError):
        execute_grasp(bare, np.eye(4))


def test_a_dead_client_is_restarted_for_the_next_trial():
    from gracelang.sim import build_world

    with build_world("bowl_knife") as world:
        G = reference_grasps("bowl_knife", "knife", world.object_pose("knife"))[0]
        pb.disconnect(physicsClientId=world.client)  # as if the physics server had crashed
        outcomes = execute_grasps(world, np.stack([G, G]), "knife")
        assert [o.success for o in outcomes] == [True, True], outcomes[0].detail
