"""The 2F-85's linkage under load (gracelang.sim.linkage): its finger links turn with the
linkage's least inertia, and holding the diner's spatula lifted by the UR5e its mimic joints
stay at their mimic values and its pads as parallel as they are open (as the real four-bar
keeps them)."""

from __future__ import annotations

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import FINGERTIP_DEPTH, gripper_model
from gracelang.sim import FloatingHand, build_world, execute_grasp, reference_grasps
from gracelang.sim.linkage import LINKAGE_ARMATURE, Linkage

ROBOT = "ur5e_2f85"
TOLERANCE = 0.03  # [rad] of a mimic joint from its mimic value, of a pad from its open turn


def _mimic_errors(body: int, client: int, linkage: Linkage) -> list[float]:
    q = pb.getJointState(body, linkage.actuated, physicsClientId=client)[0]
    return [
        abs(pb.getJointState(body, j, physicsClientId=client)[0] - (m * q + o))
        for j, m, o in linkage.mimics
    ]


def _rotation(body: int, client: int, link: int) -> np.ndarray:
    if link < 0:
        quaternion = pb.getBasePositionAndOrientation(body, physicsClientId=client)[1]
    else:
        state = pb.getLinkState(body, link, computeForwardKinematics=True, physicsClientId=client)
        quaternion = state[5]
    return np.array(pb.getMatrixFromQuaternion(quaternion)).reshape(3, 3)


def _pad_turns(body: int, client: int, base: int, pads: tuple[int, ...]) -> list[np.ndarray]:
    """Each pad's orientation (3, 3) in the gripper base's frame."""
    R_base = _rotation(body, client, base)
    return [R_base.T @ _rotation(body, client, pad) for pad in pads]


def _angle(R: np.ndarray) -> float:
    return float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)))


def _turned(now: list[np.ndarray], opened: list[np.ndarray]) -> list[float]:
    return [_angle(a.T @ b) for a, b in zip(opened, now, strict=True)]


def test_every_finger_link_turns_with_the_linkage_s_least_inertia() -> None:
    with FloatingHand("can", ROBOT) as lab:
        linkage = lab._hand.linkage
        assert linkage is not None
        for link in linkage.links():
            inertia = pb.getDynamicsInfo(lab.hand, link, physicsClientId=lab.client)[2]
            assert min(inertia) >= LINKAGE_ARMATURE * (1 - 1e-9)


def test_the_ur5e_lifting_the_spatula_keeps_its_pads_parallel() -> None:
    with build_world("diner", seed=0, robot=ROBOT) as world:
        robot = world.robot
        G = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
        back = np.eye(4)
        back[2, 3] = -(gripper_model(ROBOT).fingertip_depth - FINGERTIP_DEPTH)
        outcome = execute_grasp(world, G @ back, "spatula", keep_final_state=True)
        assert outcome.success, outcome.detail
        errors = _mimic_errors(robot.body, world.client, robot.linkage)
        assert max(errors) < TOLERANCE, errors
        now = _pad_turns(robot.body, world.client, robot.hand_link, robot.finger_links)
        robot.set_opening(world.description.gripper.max_opening)
        opened = _pad_turns(robot.body, world.client, robot.hand_link, robot.finger_links)
        assert max(_turned(now, opened)) < TOLERANCE
        world.mark_dirty()
