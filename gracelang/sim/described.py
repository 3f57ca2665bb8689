"""Any robot description in PyBullet: its arm URDF with its gripper on the flange.

What the executor needs of a robot (gracelang.sim.robot.Panda's attributes and methods) from a
description (gracelang/robots, docs/own-robot.md):

- the body: one URDF, the arm's with the gripper's links under `tip_link` at the mount
  (gracelang.sim.robot_urdf); the IK target is the gripper's base link, T_world_grasp ·
  T_grasp_base (`geometry.gripper_model`);
- home: the scene's home for this robot (`[robot.homes]`), else the description's `ready`
  pose; joint bounds, velocities and efforts from the URDF;
  accelerations from the URDF's `drake:acceleration` where it has them, else
  DEFAULT_ACCELERATION (motion.limits scales both for timing);
- self-collision: the SRDF's pairs between the arm's links (motion.selfcollision), none
  without an SRDF; the gripper's own links are never checked against each other or the arm
  (its knuckles touch by design and the mount joins it to the flange);
- the fingers: the actuated joint in position control, its mimic joints tied to it by gear
  constraints, every finger link with the linkage's least inertia (gracelang.sim.linkage);
- the links that hold the object: on each side, the finger link nearest the pad centre
  (±max_opening / 2, 0, tcp_depth in the grasp frame, fully open).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import gripper_model
from gracelang.robots import Robot
from gracelang.sim._quiet import quiet_stdout
from gracelang.sim.bodies import pose_to_pq, pq_to_pose
from gracelang.sim.linkage import Linkage, links_below, pad_links
from gracelang.sim.motion.limits import JointLimits, arm_limits
from gracelang.sim.motion.selfcollision import link_pairs
from gracelang.sim.robot import Panda, grip_pads
from gracelang.sim.robot_urdf import write_combined_urdf

DEFAULT_ACCELERATION = 5.0  # [rad/s²] per joint where the URDF gives none (before SCALE)


class DescribedRobot(Panda):
    """A fixed-base robot from a description, in a PyBullet client, fingers open at home."""

    def __init__(
        self,
        client: int,
        T_world_base: np.ndarray,
        robot: Robot,
        folder: Path,
        home: tuple[float, ...] | None = None,
    ):
        self.client, self.description = client, robot
        self.home = np.asarray(robot.arm.ready if home is None else home, dtype=float)
        model = gripper_model(robot)
        self.T_grasp_hand, self.T_grasp_tcp = model.T_grasp_base, model.T_grasp_tcp
        self.pregrasp_distance = robot.gripper.pregrasp_distance
        self.closing_force = robot.gripper.closing_force
        self.base_name = robot.arm.base_link
        combined = write_combined_urdf(robot, folder)
        position, quaternion = pose_to_pq(T_world_base)
        with quiet_stdout():  # the importer's warnings about the URDFs' details
            self.body = pb.loadURDF(
                str(combined.path),
                position,
                quaternion,
                useFixedBase=True,
                flags=pb.URDF_ENABLE_CACHED_GRAPHICS_SHAPES,
                physicsClientId=client,
            )
        joints, links = self._names()
        if robot.arm.base_link in links:  # below the URDF's root: the base pose places it
            self._place_root(T_world_base, links[robot.arm.base_link])
        self.hand_link = links[combined.names.get(robot.gripper.base_link or "", "")]
        self._arm(joints, combined.accelerations)
        self._fingers(robot, joints, combined.names)
        self.finger_links = self._pad_links()
        grip_pads(self.body, self.finger_links, client)
        inertial = pb.getLinkState(self.body, self.hand_link, physicsClientId=client)[2]
        self._frame_in_com = [-x for x in inertial]
        self._index_dofs(self._finger_rest())
        self.reset_controls()

    def _place_root(self, T_world_base: np.ndarray, base_link: int) -> None:
        """Move the root so that `base_link` (a link below it) is at T_world_base, as the
        criteria's arm puts it."""
        state = pb.getLinkState(
            self.body, base_link, computeForwardKinematics=True, physicsClientId=self.client
        )
        position, quaternion = pb.getBasePositionAndOrientation(
            self.body, physicsClientId=self.client
        )
        T_root_link = np.linalg.inv(pq_to_pose(position, quaternion)) @ pq_to_pose(
            state[4], state[5]
        )
        root = pose_to_pq(T_world_base @ np.linalg.inv(T_root_link))
        pb.resetBasePositionAndOrientation(self.body, *root, physicsClientId=self.client)

    def _arm(self, joints: dict[str, int], accelerations: dict[str, float]) -> None:
        """The arm's joints, bounds, limits, motor efforts, self-collision pairs and the links
        that never move."""
        arm = self.description.arm
        self.arm_joints = tuple(joints[j.name] for j in arm.joints)
        self.lower = np.array([j.lower for j in arm.joints])
        self.upper = np.array([j.upper for j in arm.joints])
        acceleration = [accelerations.get(j.name, DEFAULT_ACCELERATION) for j in arm.joints]
        self.limits: JointLimits = arm_limits(self.body, self.arm_joints, self.client, acceleration)
        self.arm_forces = [j.effort for j in arm.joints]
        hand = set(self._below(self.hand_link))
        self.self_pairs = [
            (a, b)
            for a, b in link_pairs(self.body, self.client, arm.srdf)
            if a not in hand and b not in hand
        ]
        self.static_links = self._welded_to_base()

    def _below(self, link: int) -> list[int]:
        """`link` and every link that hangs below it."""
        return links_below(self.body, self.client, link)

    def _names(self) -> tuple[dict[str, int], dict[str, int]]:
        """Joint name -> index and link name -> index (a link's index is its parent joint's)."""
        joints, links = {}, {}
        for j in range(pb.getNumJoints(self.body, physicsClientId=self.client)):
            info = pb.getJointInfo(self.body, j, physicsClientId=self.client)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        return joints, links

    def _welded_to_base(self) -> frozenset[int]:
        """The base (-1) and every link joined to it by fixed joints only (the UR5e's
        `base_link_inertia` carries its base mesh): they stand where the base stands."""
        welded = {-1}
        for j in range(pb.getNumJoints(self.body, physicsClientId=self.client)):
            info = pb.getJointInfo(self.body, j, physicsClientId=self.client)
            if info[2] == pb.JOINT_FIXED and info[16] in welded:
                welded.add(j)
        return frozenset(welded)

    # -- fingers (gracelang.sim.linkage) ---------------------------------------------------
    def _fingers(self, robot: Robot, joints: dict[str, int], names: dict[str, str]) -> None:
        self.linkage = Linkage(self.body, self.client, robot.gripper, joints, names)

    def _finger_rest(self) -> dict[int, tuple[float, float, float]]:
        return self.linkage.rest()

    def set_opening(self, opening: float) -> None:
        """Teleport every finger joint to a pad-to-pad opening [m]."""
        self.linkage.set_opening(opening)

    def set_fingers(self, per_finger: float) -> None:
        self.set_opening(2 * per_finger)

    def opening(self) -> float:
        """[m] distance between the finger pads, from the actuated joint by the opening curve."""
        return self.linkage.opening()

    def reset_controls(self) -> None:
        """Home configuration, fingers open, motors holding there."""
        open_half = self.description.gripper.max_opening / 2
        self.set_arm(self.home)
        self.set_fingers(open_half)
        self.hold_arm(self.home)
        self.command_fingers(open_half, self.closing_force)

    def command_fingers(self, per_finger: float, force: float) -> None:
        """Drive the fingers towards the opening 2 · per_finger [m] with `force` [N] per
        finger at the pads."""
        self.linkage.command(2 * per_finger, force)

    def _pad_links(self) -> tuple[int, int]:
        """The finger link on each side nearest the pad centre, fully open."""
        self.set_arm(self.home)
        self.set_opening(self.description.gripper.max_opening)
        T_world_grasp = self.hand_pose() @ np.linalg.inv(self.T_grasp_hand)
        return pad_links(
            self.body, self.client, self.linkage, T_world_grasp, self.description.gripper
        )
