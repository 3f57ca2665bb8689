"""The Panda arm from pybullet_data: joints, forward and inverse kinematics, collision queries.

The URDF's `panda_hand` link has its fingers along its y axis; our grasp frame closes along x, so
T_world_panda_hand = T_world_grasp · T_GRASP_PANDA_HAND (Rz(-π/2); docs/architecture.md, Frames).
"""

from __future__ import annotations

import numpy as np
import pybullet as pb
from scipy.spatial.transform import Rotation

from gracelang.geometry.gripper import (
    MAX_OPENING,
    PREGRASP_DISTANCE,
    T_GRASP_PANDA_HAND,
    T_GRASP_TCP,
)
from gracelang.sim.assets import PANDA_URDF
from gracelang.sim.bodies import pose_to_pq, pq_to_pose
from gracelang.sim.motion.limits import JointLimits, arm_limits
from gracelang.sim.motion.selfcollision import find_panda_srdf, link_pairs

ARM_JOINTS = tuple(range(7))
FINGER_JOINTS = (9, 10)
HAND_LINK = 8
FINGER_LINKS = (9, 10)
FINGER_FRICTION = 1.5
FINGER_SPINNING_FRICTION = 0.05  # resists the object turning about the closing axis in the grip
FINGER_OPEN = MAX_OPENING / 2  # [m] per finger, fully open
ARM_FORCE = 240.0  # [N m] position-control effort while holding a pose
CLOSING_FORCE = 40.0  # [N] per finger, panda.toml's closing_force
IK_POSITION_TOLERANCE = 0.002  # [m]
IK_ANGLE_TOLERANCE = 0.02  # [rad]


def rotation_angle(R: np.ndarray) -> float:
    """Angle of a rotation matrix [rad]."""
    return float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)))


def _boxes_overlap(a: tuple, b: tuple, margin: float) -> bool:
    """Whether two axis-aligned boxes ((min xyz), (max xyz)) come within `margin` of each other."""
    (a_low, a_high), (b_low, b_high) = a, b
    return all(a_low[i] - margin <= b_high[i] and b_low[i] - margin <= a_high[i] for i in range(3))


def grip_pads(body: int, links: tuple[int, ...] | list[int], client: int) -> None:
    """The finger pads' friction, the same for every hand the executor simulates."""
    for link in links:
        pb.changeDynamics(
            body,
            link,
            lateralFriction=FINGER_FRICTION,
            spinningFriction=FINGER_SPINNING_FRICTION,
            physicsClientId=client,
        )


class Panda:
    """A fixed-base Panda in a PyBullet client, with its fingers open at home.

    The executor reads a robot through the attributes below and the methods of this class;
    `gracelang.sim.described.DescribedRobot` gives the same for any robot description.
    """

    arm_joints: tuple[int, ...] = ARM_JOINTS
    hand_link = HAND_LINK  # the gripper's base link: IK targets T_world_grasp · T_grasp_hand
    finger_links: tuple[int, ...] = FINGER_LINKS  # the links that hold the object
    base_name = "panda_link0"  # the fixed base link (index -1), for messages
    static_links: frozenset[int] = frozenset({-1})  # the base and what is welded to it
    closing_force = CLOSING_FORCE  # [N] per finger
    pregrasp_distance = PREGRASP_DISTANCE  # [m] behind the grasp, where the approach starts
    T_grasp_hand: np.ndarray = T_GRASP_PANDA_HAND  # (4, 4) the hand link in the grasp frame
    T_grasp_tcp: np.ndarray = T_GRASP_TCP  # (4, 4) the TCP (between the pads) in the grasp frame

    def __init__(self, client: int, T_world_base: np.ndarray, home: tuple[float, ...]):
        self.client, self.home = client, np.asarray(home, dtype=float)
        position, quaternion = pose_to_pq(T_world_base)
        self.body = pb.loadURDF(
            PANDA_URDF,
            position,
            quaternion,
            useFixedBase=True,
            flags=pb.URDF_ENABLE_CACHED_GRAPHICS_SHAPES,
            physicsClientId=client,
        )
        info = [pb.getJointInfo(self.body, j, physicsClientId=client) for j in ARM_JOINTS]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.limits: JointLimits = arm_limits(self.body, ARM_JOINTS, client)
        self.self_pairs = link_pairs(self.body, client, find_panda_srdf())
        grip_pads(self.body, FINGER_LINKS, client)
        # calculateJacobian takes points relative to the link's centre of mass, not its frame.
        inertial = pb.getLinkState(self.body, HAND_LINK, physicsClientId=client)[2]
        self._frame_in_com = [-x for x in inertial]
        self.arm_forces = [ARM_FORCE] * 7
        self._index_dofs({j: (0.0, FINGER_OPEN, FINGER_OPEN) for j in FINGER_JOINTS})
        self.reset_controls()

    def _index_dofs(self, others: dict[int, tuple[float, float, float]]) -> None:
        """Where the arm's joints sit among the body's degrees of freedom (PyBullet's IK and
        Jacobians take every movable joint in index order), and (lower, upper, rest) of the
        others (the fingers), which the IK keeps at rest."""
        n = pb.getNumJoints(self.body, physicsClientId=self.client)
        movable = [
            j
            for j in range(n)
            if pb.getJointInfo(self.body, j, physicsClientId=self.client)[2] != pb.JOINT_FIXED
        ]
        self._dof_joints = movable
        self._arm_dofs = [movable.index(j) for j in self.arm_joints]
        rest = [others.get(j, (0.0, 0.0, 0.0)) for j in movable if j not in self.arm_joints]
        self._other_dofs = (
            [r[0] for r in rest],
            [r[1] for r in rest],
            [r[2] for r in rest],
        )

    def _all_dofs(self, q: np.ndarray, rest: list[float]) -> list[float]:
        """Every degree of freedom's value: the arm's q and the others' `rest`."""
        values = list(rest)
        for dof, value in zip(self._arm_dofs, q, strict=True):
            values.insert(dof, value)
        return values

    # -- joint state ----------------------------------------------------------------------
    def set_arm(self, q: np.ndarray) -> None:
        """Teleport the arm joints (no dynamics), e.g. along a collision-checked path."""
        for j, value in zip(self.arm_joints, q, strict=True):
            pb.resetJointState(self.body, j, float(value), physicsClientId=self.client)

    def set_fingers(self, per_finger: float) -> None:
        for j in FINGER_JOINTS:
            pb.resetJointState(self.body, j, per_finger, physicsClientId=self.client)

    def arm_q(self) -> np.ndarray:
        states = pb.getJointStates(self.body, self.arm_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def opening(self) -> float:
        """[m] distance between the finger pads."""
        states = pb.getJointStates(self.body, FINGER_JOINTS, physicsClientId=self.client)
        return float(states[0][0] + states[1][0])

    def reset_controls(self) -> None:
        """Home configuration, fingers open, motors holding there."""
        self.set_arm(self.home)
        self.set_fingers(FINGER_OPEN)
        self.hold_arm(self.home)
        self.command_fingers(FINGER_OPEN, 40.0)

    def hold_arm(self, q: np.ndarray) -> None:
        pb.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            pb.POSITION_CONTROL,
            targetPositions=list(q),
            forces=self.arm_forces,
            physicsClientId=self.client,
        )

    def track_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        """Motor targets for a trajectory's state: position q and velocity qd."""
        pb.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            pb.POSITION_CONTROL,
            targetPositions=list(q),
            targetVelocities=list(qd),
            forces=self.arm_forces,
            physicsClientId=self.client,
        )

    def command_fingers(self, per_finger: float, force: float) -> None:
        pb.setJointMotorControlArray(
            self.body,
            FINGER_JOINTS,
            pb.POSITION_CONTROL,
            targetPositions=[per_finger] * 2,
            forces=[force] * 2,
            positionGains=[0.05] * 2,
            physicsClientId=self.client,
        )

    # -- kinematics -----------------------------------------------------------------------
    def hand_pose(self) -> np.ndarray:
        """(4, 4) current pose of the `panda_hand` link."""
        state = pb.getLinkState(
            self.body, self.hand_link, computeForwardKinematics=True, physicsClientId=self.client
        )
        return pq_to_pose(state[4], state[5])

    def link_origins(self, q: np.ndarray) -> np.ndarray:
        """(L, 3) world positions of every link frame at q (the arm is left there)."""
        self.set_arm(q)
        n = pb.getNumJoints(self.body, physicsClientId=self.client)
        states = pb.getLinkStates(
            self.body, list(range(n)), computeForwardKinematics=True, physicsClientId=self.client
        )
        return np.array([state[4] for state in states])

    def grasp_pose(self) -> np.ndarray:
        """(4, 4) current pose of the hand in our grasp frame convention."""
        return self.hand_pose() @ np.linalg.inv(self.T_grasp_hand)

    def ik(self, T_world_hand: np.ndarray, seeds: list[np.ndarray]) -> np.ndarray | None:
        """Joint angles putting `panda_hand` at the pose, trying each seed; None if none works."""
        position, quaternion = pose_to_pq(T_world_hand)
        saved = self.arm_q()
        try:
            for seed in seeds:
                q = self._ik_from(
                    np.clip(seed, self.lower, self.upper), position, quaternion, T_world_hand
                )
                if q is not None:
                    return q
            return None
        finally:
            self.set_arm(saved)

    def track(self, T_world_hand: np.ndarray, q_from: np.ndarray) -> np.ndarray | None:
        """Joint angles for a hand pose close to the one at `q_from` (a path's next waypoint):
        damped least squares from q_from, which stays on its branch of the null space, else
        `ik` seeded by it; None if neither works."""
        saved = self.arm_q()
        try:
            q = self._dls(np.clip(q_from, self.lower, self.upper), T_world_hand)
        finally:
            self.set_arm(saved)
        return q if q is not None else self.ik(T_world_hand, [q_from])

    def _ik_from(self, seed, position, quaternion, T_target) -> np.ndarray | None:
        """PyBullet's IK for a first guess, then damped least squares with joint limits."""
        self.set_arm(seed)
        lower, upper, rest = self._other_dofs
        solution = pb.calculateInverseKinematics(
            self.body,
            self.hand_link,
            position,
            quaternion,
            lowerLimits=[*self.lower, *lower],
            upperLimits=[*self.upper, *upper],
            jointRanges=[*(self.upper - self.lower), *np.subtract(upper, lower).tolist()],
            restPoses=[*seed, *rest],
            maxNumIterations=50,
            residualThreshold=1e-5,
            physicsClientId=self.client,
        )
        q = np.clip(np.array(solution)[self._arm_dofs], self.lower, self.upper)
        return self._dls(q, T_target)

    def _dls(
        self, q: np.ndarray, T_target: np.ndarray, iterations: int = 60, damping: float = 0.05
    ) -> np.ndarray | None:
        zeros = [0.0] * len(self._dof_joints)
        rest = self._other_dofs[2]
        for _ in range(iterations):
            self.set_arm(q)
            T = self.hand_pose()
            dp = T_target[:3, 3] - T[:3, 3]
            dr = Rotation.from_matrix(T_target[:3, :3] @ T[:3, :3].T).as_rotvec()
            if (
                np.linalg.norm(dp) < IK_POSITION_TOLERANCE
                and np.linalg.norm(dr) < IK_ANGLE_TOLERANCE
            ):
                return q
            q_all = self._all_dofs(q, rest)
            linear, angular = pb.calculateJacobian(
                self.body,
                self.hand_link,
                self._frame_in_com,
                q_all,
                zeros,
                zeros,
                physicsClientId=self.client,
            )
            arm = self._arm_dofs
            J = np.vstack([np.asarray(linear)[:, arm], np.asarray(angular)[:, arm]])  # (6, n)
            error = np.concatenate([dp, dr])
            step = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(6), error)
            q = np.clip(q + np.clip(step, -0.3, 0.3), self.lower, self.upper)
        return None

    # -- collisions -----------------------------------------------------------------------
    def contacts(self, bodies: list[int], margin: float = 0.0) -> list[tuple[int, int, float]]:
        """(body, robot link, distance) of every obstacle closer than `margin` at the current q.

        The fixed base link (-1) and the links welded to it (`static_links`) are left out: they
        stand on the floor and never move.
        """
        hits = []
        for body in bodies:
            for c in pb.getClosestPoints(self.body, body, margin, physicsClientId=self.client):
                if c[3] not in self.static_links:
                    hits.append((body, c[3], c[8]))
        return hits

    def self_contacts(self, margin: float = 0.0) -> list[tuple[int, int, float]]:
        """(link, link, distance) of the self-collision pairs (the SRDF's, `self_pairs`) closer
        than `margin` at the current q. Only pairs whose bounding boxes (grown by `margin`)
        overlap are measured: two links farther apart than that have no point closer."""
        links = {k for pair in self.self_pairs for k in pair}
        boxes = {k: pb.getAABB(self.body, k, physicsClientId=self.client) for k in links}
        return [
            (a, b, c[8])
            for a, b in self.self_pairs
            if _boxes_overlap(boxes[a], boxes[b], margin)
            for c in pb.getClosestPoints(
                self.body, self.body, margin, a, b, physicsClientId=self.client
            )
        ]
