"""A robot description in the simulator: the UR5e with the Robotiq 2F-85 of `ur5e_2f85`.

Its body, home, limits and fingers come from the description; the linkage closes as one; a
reference grasp with the 2F-85's fingertips where the Panda's would be lifts the diner's spatula.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pybullet as pb
import pytest

from gracelang.geometry.gripper import FINGERTIP_DEPTH, gripper_model
from gracelang.robots import resolve_robot
from gracelang.scenes import SceneError, load_scene
from gracelang.sim import ROBOT_ERROR, SUCCESS, build_world, execute_grasp, reference_grasps
from gracelang.sim.described import DEFAULT_ACCELERATION, DescribedRobot
from gracelang.sim.robot import Panda

ROBOT = "ur5e_2f85"


@pytest.fixture(scope="module")
def diner():
    with build_world("diner", seed=0, robot=ROBOT) as world:
        yield world


def _link_name(world, link: int) -> str:
    return pb.getJointInfo(world.robot.body, link, physicsClientId=world.client)[12].decode()


def test_the_world_builds_the_described_robot_at_its_ready_pose(diner) -> None:
    robot, description = diner.robot, resolve_robot(ROBOT)
    assert isinstance(robot, DescribedRobot)
    np.testing.assert_allclose(robot.arm_q(), description.arm.ready, atol=1e-9)
    assert robot.limits.names == tuple(j.name for j in description.arm.joints)
    np.testing.assert_allclose(robot.limits.acceleration, 0.5 * 2.5)  # drake:acceleration
    assert robot.self_pairs == []  # no SRDF
    assert robot.opening() == pytest.approx(description.gripper.max_opening, abs=1e-9)
    assert [_link_name(diner, k) for k in robot.finger_links] == [
        "left_inner_finger_pad",
        "right_inner_finger_pad",
    ]
    assert robot.closing_force == description.gripper.closing_force
    # the base mesh hangs on a fixed joint below base_link: it stands on the floor, no obstacle
    assert {_link_name(diner, k) for k in robot.static_links - {-1}} == {
        "base_link_inertia",
        "base",
    }


def test_the_gripper_sits_where_the_description_puts_it(diner) -> None:
    """The hand link is the gripper's base: at home, the grasp frame it gives is the flange's
    pose times the mount and the description's grasp frame."""
    robot = diner.robot
    T_base_grasp = np.linalg.inv(gripper_model(ROBOT).T_grasp_base)
    np.testing.assert_allclose(robot.hand_pose() @ T_base_grasp, robot.grasp_pose(), atol=1e-9)
    assert robot.grasp_pose()[2, 2] == pytest.approx(-1.0, abs=1e-3)  # ready: tool down


def test_the_linkage_closes_as_one(diner) -> None:
    diner.reset()
    robot = diner.robot
    robot.command_fingers(0.0, robot.closing_force)
    for _ in range(60):
        pb.stepSimulation(physicsClientId=diner.client)
    assert robot.opening() < 0.005
    q = pb.getJointState(robot.body, robot.linkage.actuated, physicsClientId=diner.client)[0]
    for joint, multiplier, offset in robot.linkage.mimics:
        value = pb.getJointState(robot.body, joint, physicsClientId=diner.client)[0]
        assert value == pytest.approx(multiplier * q + offset, abs=0.01)
    diner.mark_dirty()


def test_a_grasp_with_the_fingertips_where_the_panda_s_are_lifts_the_spatula(diner) -> None:
    """The diner's reference grasp (made for the Panda hand) moved back along its approach
    until the 2F-85's fingertips are where the Panda's would be (a 2F-85 grasp at the Panda's
    TCP would put its longer fingers 7 mm into the table)."""
    G = reference_grasps("diner", "spatula", diner.object_pose("spatula"))[0]
    back = np.eye(4)
    back[2, 3] = -(gripper_model(ROBOT).fingertip_depth - FINGERTIP_DEPTH)
    outcome = execute_grasp(diner, G @ back, "spatula")
    assert outcome.success and outcome.category == SUCCESS, outcome.detail
    assert outcome.grip is not None  # measured in the grip frame between the 2F-85's pads


def test_the_shipped_panda_is_pybullet_data_s() -> None:
    with build_world("bowl", seed=0) as world:
        assert type(world.robot) is Panda


def test_a_home_inside_the_scene_is_the_failure_it_is() -> None:
    """The UR5e's ready pose reaches into the shelf's front (its wrist_2_link): from there no
    motion can start, and the outcome says so rather than that no path was found."""
    shelf = load_scene("shelf")
    at_ready = dataclasses.replace(shelf, robot=dataclasses.replace(shelf.robot, homes=()))
    with build_world(at_ready, seed=0, robot=ROBOT) as world:
        G = reference_grasps("shelf", "mug", world.object_pose("mug"))[0]
        outcome = execute_grasp(world, G, "mug")
    assert outcome.category == ROBOT_ERROR
    assert outcome.detail.startswith("home collides with shelf (wrist_2_link)"), outcome.detail


def test_the_scene_s_home_for_the_robot_is_where_it_starts() -> None:
    shelf = load_scene("shelf")
    with build_world(shelf, seed=0, robot=ROBOT) as world:
        assert world.robot is not None
        assert tuple(world.robot.home) == shelf.robot.home_of(ROBOT)
        assert tuple(world.robot.arm_q()) == pytest.approx(shelf.robot.home_of(ROBOT))


def test_a_scene_s_home_of_the_wrong_length_is_named() -> None:
    shelf = load_scene("shelf")
    short = dataclasses.replace(
        shelf, robot=dataclasses.replace(shelf.robot, homes=((ROBOT, (0.0,)),))
    )
    with pytest.raises(SceneError, match=re.escape(f"robot.homes.{ROBOT}")):
        build_world(short, seed=0, robot=ROBOT)


def test_an_arm_with_an_srdf_checks_its_own_links_and_not_the_gripper_s() -> None:
    """The xArm7's SRDF gives its self-collision pairs; its URDF no accelerations."""
    with build_world("bowl", seed=0, robot="xarm7_2f85") as world:
        robot = world.robot
        assert isinstance(robot, DescribedRobot) and len(robot.arm_joints) == 7
        np.testing.assert_allclose(robot.limits.acceleration, 0.5 * DEFAULT_ACCELERATION)
        hand = set(robot._below(robot.hand_link))
        assert robot.self_pairs and not hand & {k for pair in robot.self_pairs for k in pair}


def test_a_base_link_below_the_root_is_placed_at_the_base(diner) -> None:
    """(The shipped arms stand on their URDF's root; the UR5e's `base` link, turned π about z
    below it, stands in for an arm whose base link is not the root.)"""
    robot = diner.robot
    _, links = robot._names()
    T_world_base = np.eye(4)
    T_world_base[:3, 3] = (0.1, -0.2, 0.3)
    robot._place_root(T_world_base, links["base"])
    state = pb.getLinkState(robot.body, links["base"], 1, physicsClientId=diner.client)
    np.testing.assert_allclose(state[4], (0.1, -0.2, 0.3), atol=1e-9)
    np.testing.assert_allclose(
        np.abs(pb.getMatrixFromQuaternion(state[5])), np.eye(3).ravel(), atol=1e-9
    )
    diner.reset()
