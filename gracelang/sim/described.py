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
  constraints (PyBullet ignores URDF `<mimic>`), so that a linkage such as the 2F-85's moves as
  one and stops as one where a pad meets the object. A pad-to-pad opening maps to the actuated
  joint by the description's opening curve; the motor's effort is the description's closing
  force per finger times |d opening / d q| (virtual work over both fingers);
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
from gracelang.sim.motion.limits import JointLimits, arm_limits
from gracelang.sim.motion.selfcollision import link_pairs
from gracelang.sim.robot import Panda, grip_pads
from gracelang.sim.robot_urdf import write_combined_urdf

DEFAULT_ACCELERATION = 5.0  # [rad/s²] per joint where the URDF gives none (before SCALE)
FINGER_GAIN = 0.3  # position gain of the actuated finger joint
# [s] the fingers cross their whole travel in this time at most: within the executor's close
# phase (execute.CLOSE_STEPS, 0.25 s), as the Panda's do
FINGER_TRAVEL_TIME = 0.2
GEAR_FORCE = 1000.0  # [N m] or [N] a gear constraint may apply to keep a mimic joint in step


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
        n = pb.getNumJoints(self.body, physicsClientId=self.client)
        parent = {
            j: pb.getJointInfo(self.body, j, physicsClientId=self.client)[16] for j in range(n)
        }
        out = []
        for j in range(n):
            k = j
            while k >= 0 and k != link:
                k = parent[k]
            if k == link:
                out.append(j)
        return out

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

    # -- fingers --------------------------------------------------------------------------
    def _fingers(self, robot: Robot, joints: dict[str, int], names: dict[str, str]) -> None:
        """The actuated joint, the mimics as (index, multiplier, offset), the opening curve and
        the actuated joint's effort for the closing force; gear constraints on the mimics."""
        actuated, *mimics = robot.gripper.joints
        self._actuated = joints[names.get(actuated.name, actuated.name)]
        self._actuated_joint = actuated
        self._mimics = [(joints[names.get(m.name, m.name)], m.multiplier, m.offset) for m in mimics]
        curve = np.array(robot.gripper.opening_curve, dtype=float)  # (n, 2): opening, q
        if len(curve) < 2:  # a linear joint between its open and closed values
            curve = np.array([[0.0, actuated.closed], [robot.gripper.max_opening, actuated.open]])
        order = np.argsort(curve[:, 1])
        self._q_curve, self._opening_curve = curve[order, 1], curve[order, 0]
        slope = abs(np.ptp(self._opening_curve) / max(np.ptp(self._q_curve), 1e-9))
        self._torque_per_newton = slope  # effort = closing force per finger · |d opening / d q|
        self._finger_speed = float(np.ptp(self._q_curve)) / FINGER_TRAVEL_TIME
        for j, _, _ in self._mimics:  # no default velocity motor fights the gear
            pb.setJointMotorControl2(
                self.body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=self.client
            )
        for j, multiplier, _ in self._mimics:
            c = pb.createConstraint(
                self.body,
                self._actuated,
                self.body,
                j,
                jointType=pb.JOINT_GEAR,
                jointAxis=[1, 0, 0],
                parentFramePosition=[0, 0, 0],
                childFramePosition=[0, 0, 0],
                physicsClientId=self.client,
            )
            pb.changeConstraint(
                c, gearRatio=-multiplier, maxForce=GEAR_FORCE, erp=1.0, physicsClientId=self.client
            )

    def _finger_rest(self) -> dict[int, tuple[float, float, float]]:
        """(lower, upper, rest) of every finger joint for the IK: held open."""
        q_open = self._actuated_joint.open
        out = {self._actuated: (q_open, q_open, q_open)}
        for j, multiplier, offset in self._mimics:
            value = multiplier * q_open + offset
            out[j] = (value, value, value)
        return out

    def _joint_value(self, opening: float) -> float:
        return float(np.interp(opening, self._opening_curve[::-1], self._q_curve[::-1]))

    def set_opening(self, opening: float) -> None:
        """Teleport every finger joint to a pad-to-pad opening [m]."""
        q = self._joint_value(opening)
        pb.resetJointState(self.body, self._actuated, q, physicsClientId=self.client)
        for j, multiplier, offset in self._mimics:
            pb.resetJointState(self.body, j, multiplier * q + offset, physicsClientId=self.client)

    def set_fingers(self, per_finger: float) -> None:
        self.set_opening(2 * per_finger)

    def opening(self) -> float:
        """[m] distance between the finger pads, from the actuated joint by the opening curve."""
        q = pb.getJointState(self.body, self._actuated, physicsClientId=self.client)[0]
        return float(np.interp(q, self._q_curve, self._opening_curve))

    def reset_controls(self) -> None:
        """Home configuration, fingers open, motors holding there."""
        open_half = self.description.gripper.max_opening / 2
        self.set_arm(self.home)
        self.set_fingers(open_half)
        self.hold_arm(self.home)
        self.command_fingers(open_half, self.closing_force)

    def command_fingers(self, per_finger: float, force: float) -> None:
        """Drive the actuated joint towards the opening 2 · per_finger [m] with `force` [N] per
        finger at the pads; the gear constraints carry the mimic joints along."""
        pb.setJointMotorControl2(
            self.body,
            self._actuated,
            pb.POSITION_CONTROL,
            targetPosition=self._joint_value(2 * per_finger),
            force=force * self._torque_per_newton,
            positionGain=FINGER_GAIN,
            maxVelocity=self._finger_speed,
            physicsClientId=self.client,
        )

    def _pad_links(self) -> tuple[int, int]:
        """The finger link on each side nearest the pad centre, fully open (grasp frame)."""
        self.set_arm(self.home)
        self.set_opening(self.description.gripper.max_opening)
        T_grasp_world = np.linalg.inv(self.hand_pose() @ np.linalg.inv(self.T_grasp_hand))
        below = self._finger_descendants()
        half = self.description.gripper.max_opening / 2
        picked = []
        for side in (1.0, -1.0):
            pad = np.array([side * half, 0.0, self.description.gripper.tcp_depth])
            best, best_distance = -1, np.inf
            for link in below:
                lo, hi = pb.getAABB(self.body, link, physicsClientId=self.client)
                centre = T_grasp_world @ np.array([*((np.add(lo, hi)) / 2), 1.0])
                distance = float(np.linalg.norm(centre[:3] - pad))
                if distance < best_distance:
                    best, best_distance = link, distance
            picked.append(best)
        return picked[0], picked[1]

    def _finger_descendants(self) -> list[int]:
        """Links below a finger joint that have collision geometry."""
        roots = [self._actuated, *(j for j, _, _ in self._mimics)]
        below = sorted({k for root in roots for k in self._below(root)})
        return [
            k for k in below if pb.getCollisionShapeData(self.body, k, physicsClientId=self.client)
        ]
