"""The shipped Panda description reproduces the gripper numbers the criteria were built with."""

from __future__ import annotations

import numpy as np
import pytest

from gracelang.geometry import dimensions, gripper
from gracelang.robots import file_hash, resolve_robot
from gracelang.robots.urdf import read_urdf

# The Panda hand's numbers as the criteria, the sampler, the stability weights and the seed-0
# references were made with.
PANDA_NUMBERS = {
    "TCP_OFFSET": 0.1034,
    "FINGER_MOUNT": 0.0584,
    "FINGERTIP_DEPTH": 0.1122,
    "FINGER_LENGTH": 0.0545,
    "FINGER_THICKNESS": 0.0264,
    "FINGER_WIDTH": 0.022,
    "PAD_WIDTH": 0.0175,
    "PAD_LENGTH": 0.0185,
    "MAX_OPENING": 0.08,
    "PREGRASP_DISTANCE": 0.05,
    "DEFAULT_PADDING": 0.002,
}
PANDA_ARRAYS = {
    "PALM_CENTER": [-0.0018, 0.0, 0.0200],
    "PALM_HALF_EXTENTS": [0.1022, 0.0317, 0.0460],
    "WRIST_CENTER": [0.0170, 0.0, -0.0275],
    "WRIST_HALF_EXTENTS": [0.0710, 0.0440, 0.0275],
    "R_GRASP_PANDA_HAND": [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
}


@pytest.mark.parametrize("name", sorted(PANDA_NUMBERS))
def test_each_dimension_is_the_panda_s_exactly(name: str) -> None:
    assert getattr(dimensions, name) == PANDA_NUMBERS[name]
    assert getattr(gripper, name) == PANDA_NUMBERS[name]


@pytest.mark.parametrize("name", sorted(PANDA_ARRAYS))
def test_each_array_is_the_panda_s_exactly(name: str) -> None:
    assert np.array_equal(getattr(gripper, name), np.array(PANDA_ARRAYS[name]))


def test_the_frames_are_exact_and_carry_no_negative_zero() -> None:
    T_hand = np.eye(4)
    T_hand[:3, :3] = PANDA_ARRAYS["R_GRASP_PANDA_HAND"]
    assert np.array_equal(gripper.T_GRASP_PANDA_HAND, T_hand)
    assert not np.signbit(gripper.T_GRASP_PANDA_HAND[gripper.T_GRASP_PANDA_HAND == 0]).any()
    T_tcp = np.eye(4)
    T_tcp[2, 3] = 0.1034
    assert np.array_equal(gripper.T_GRASP_TCP, T_tcp)


def test_the_model_of_the_named_panda_is_the_module_s() -> None:
    model = gripper.gripper_model("panda")
    for opening in (0.0, 0.031, 0.08):
        pairs = zip(
            model.hand_boxes(opening, 0.002), gripper.hand_boxes(opening, 0.002), strict=True
        )
        for a, b in pairs:
            assert a.name == b.name
            assert np.array_equal(a.center, b.center)
            assert np.array_equal(a.half_extents, b.half_extents)
        for mine, module in (
            (model.closing_region(opening), gripper.closing_region(opening)),
            (model.finger_region(opening), gripper.finger_region(opening)),
        ):
            assert np.array_equal(mine.center, module.center)
            assert np.array_equal(mine.half_extents, module.half_extents)
    centers, halves = model.box_arrays(0.05, wrist=True)
    assert np.array_equal(centers, gripper.box_arrays(0.05, wrist=True)[0])
    assert np.array_equal(halves, gripper.box_arrays(0.05, wrist=True)[1])
    assert len(centers) == 4


def test_finger_joints_follow_the_opening_with_the_mimic() -> None:
    values = gripper.gripper_model("panda").finger_joint_values(0.06)
    assert values == pytest.approx({"panda_finger_joint1": 0.03, "panda_finger_joint2": 0.03})
    assert gripper.finger_joint_positions(1.0) == pytest.approx(0.04)  # clipped fully open


def test_the_description_agrees_with_the_urdf() -> None:
    robot = resolve_robot("panda")
    urdf = read_urdf(robot.arm.urdf, "test")
    assert urdf.joints["panda_hand_tcp_joint"].xyz[2] == robot.gripper.tcp_depth
    finger = urdf.joints["panda_finger_joint1"]
    assert finger.xyz[2] == robot.gripper.finger.mount_depth
    assert 2 * finger.upper == robot.gripper.max_opening
    assert robot.gripper.joints[0].open == finger.upper
    assert urdf.joints["panda_finger_joint2"].mimic == robot.gripper.joints[1].mimic
    mount = np.array(robot.arm.T_flange_gripper)
    hand_joint = urdf.joints["panda_hand_joint"]
    angle = hand_joint.rpy[2]
    expected = [[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]]
    assert np.allclose(mount[:2, :2], expected) and np.allclose(mount[:3, 3], hand_joint.xyz)
    assert [j.name for j in robot.arm.joints] == [f"panda_joint{i}" for i in range(1, 8)]
    assert robot.arm.joints[3].upper == -0.0698  # joint limits come from the URDF


def test_the_ready_pose_and_the_closing_force_are_the_executor_s() -> None:
    from gracelang.criteria.execution.robot import load_panda
    from gracelang.sim.execute import CLOSE_FORCE

    robot = resolve_robot("panda")
    assert robot.arm.ready == (0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398)
    assert load_panda().ready == robot.arm.ready
    assert robot.gripper.closing_force == CLOSE_FORCE


def test_file_hash_is_stable_and_separates_the_parts() -> None:
    robot = resolve_robot("panda")
    assert file_hash(robot) == file_hash(resolve_robot(robot.source))
    assert len({file_hash(robot), file_hash(robot, "arm"), file_hash(robot, "gripper")}) == 3
