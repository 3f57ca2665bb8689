"""A gripper's finger joints in a PyBullet body, driven as the description says.

The actuated joint runs in position control; its mimic joints are tied to it by gear
constraints (PyBullet ignores URDF `<mimic>`), so that a linkage such as the 2F-85's moves as
one and stops as one where a pad meets the object. Every finger link turns with at least
LINKAGE_ARMATURE of inertia about each axis, as the MuJoCo hand's linkage joints have
armature: links of a few grams pressed by the closing force otherwise let the gear
constraints give way, and the 2F-85's pads tilt instead of staying parallel. A pad-to-pad
opening maps to the actuated joint by the description's opening curve; the motor's effort is
the closing force per finger times |d opening / d q| (virtual work over both fingers). The
arm executor's robot (gracelang.sim.described) and the floating hand (gracelang.sim.floating)
share it.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb

from gracelang.robots import Gripper

FINGER_GAIN = 0.3  # position gain of the actuated finger joint
# [s] the fingers cross their whole travel in this time at most: within the executor's close
# phase (execute.CLOSE_STEPS, 0.25 s), as the Panda's do
FINGER_TRAVEL_TIME = 0.2
GEAR_FORCE = 1000.0  # [N m] or [N] a gear constraint may apply to keep a mimic joint in step
# [kg m²] the least inertia of a finger link about each of its principal axes (the MuJoCo
# hand's LINKAGE_ARMATURE): the 2F-85's links have 1e-6 .. 3e-5, and closed on an object with
# 100 N per pad their inner finger joints then run 0.1 .. 0.3 rad past their mimic values
# (pads tilted, held at the corners of their tips); with it they stay within 0.02 rad. An
# object pressed on an inner knuckle (the floating hand's, free in zero gravity) still turns
# that side's outer knuckle off finger_joint: the gear between the fingers gives way there
LINKAGE_ARMATURE = 1e-3


def joint_curve(gripper: Gripper) -> tuple[np.ndarray, np.ndarray]:
    """(q (n,), opening (n,) [m]): the actuated joint's values in increasing order and the
    pad-to-pad opening at each, from the description's opening curve (or a straight line
    between its open and closed values)."""
    actuated = gripper.joints[0]
    curve = np.array(gripper.opening_curve, dtype=float)  # (n, 2): opening, q
    if len(curve) < 2:  # a linear joint between its open and closed values
        curve = np.array([[0.0, actuated.closed], [gripper.max_opening, actuated.open]])
    order = np.argsort(curve[:, 1])
    return curve[order, 1], curve[order, 0]


def finger_drive(q_curve: np.ndarray, opening_curve: np.ndarray) -> tuple[float, float]:
    """(effort per newton at the pads, speed [rad/s or m/s]) of the actuated joint: its effort
    is the closing force per finger times |d opening / d q|, and it crosses its whole travel
    in FINGER_TRAVEL_TIME."""
    slope = abs(np.ptp(opening_curve) / max(np.ptp(q_curve), 1e-9))
    return float(slope), float(np.ptp(q_curve)) / FINGER_TRAVEL_TIME


class Linkage:
    """The finger joints of `gripper` in `body`; `joints` maps the body's joint names to
    indices and `names` a gripper joint's own name to its name in the body."""

    def __init__(
        self,
        body: int,
        client: int,
        gripper: Gripper,
        joints: dict[str, int],
        names: dict[str, str] | None = None,
    ):
        names = names or {}
        self.body, self.client = body, client
        actuated, *mimics = gripper.joints
        self.actuated = joints[names.get(actuated.name, actuated.name)]
        self.actuated_joint = actuated
        self.mimics = [(joints[names.get(m.name, m.name)], m.multiplier, m.offset) for m in mimics]
        self.q_curve, self.opening_curve = joint_curve(gripper)
        self.torque_per_newton, self.speed = finger_drive(self.q_curve, self.opening_curve)
        for link in self.links():
            inertia = pb.getDynamicsInfo(body, link, physicsClientId=client)[2]
            pb.changeDynamics(
                body,
                link,
                localInertiaDiagonal=[max(float(i), LINKAGE_ARMATURE) for i in inertia],
                physicsClientId=client,
            )
        for j, _, _ in self.mimics:  # no default velocity motor fights the gear
            pb.setJointMotorControl2(
                body, j, pb.VELOCITY_CONTROL, force=0.0, physicsClientId=client
            )
        for j, multiplier, _ in self.mimics:
            c = pb.createConstraint(
                body,
                self.actuated,
                body,
                j,
                jointType=pb.JOINT_GEAR,
                jointAxis=[1, 0, 0],
                parentFramePosition=[0, 0, 0],
                childFramePosition=[0, 0, 0],
                physicsClientId=client,
            )
            pb.changeConstraint(
                c, gearRatio=-multiplier, maxForce=GEAR_FORCE, erp=1.0, physicsClientId=client
            )

    @property
    def roots(self) -> list[int]:
        """Every finger joint's index, the actuated one first."""
        return [self.actuated, *(j for j, _, _ in self.mimics)]

    def links(self) -> list[int]:
        """Every link that moves with a finger joint (the joints' links and what hangs below
        them), in index order."""
        return sorted({k for root in self.roots for k in links_below(self.body, self.client, root)})

    def rest(self) -> dict[int, tuple[float, float, float]]:
        """(lower, upper, rest) of every finger joint for the IK: held open."""
        q_open = self.actuated_joint.open
        out = {self.actuated: (q_open, q_open, q_open)}
        for j, multiplier, offset in self.mimics:
            value = multiplier * q_open + offset
            out[j] = (value, value, value)
        return out

    def joint_value(self, opening: float) -> float:
        """The actuated joint's value for a pad-to-pad opening [m]."""
        return float(np.interp(opening, self.opening_curve[::-1], self.q_curve[::-1]))

    def set_opening(self, opening: float) -> None:
        """Teleport every finger joint to a pad-to-pad opening [m]."""
        q = self.joint_value(opening)
        pb.resetJointState(self.body, self.actuated, q, physicsClientId=self.client)
        for j, multiplier, offset in self.mimics:
            pb.resetJointState(self.body, j, multiplier * q + offset, physicsClientId=self.client)

    def opening(self) -> float:
        """[m] distance between the finger pads, from the actuated joint by the opening curve."""
        q = pb.getJointState(self.body, self.actuated, physicsClientId=self.client)[0]
        return float(np.interp(q, self.q_curve, self.opening_curve))

    def command(self, opening: float, force: float) -> None:
        """Drive the actuated joint towards `opening` [m] with `force` [N] per finger at the
        pads; the gear constraints carry the mimic joints along."""
        pb.setJointMotorControl2(
            self.body,
            self.actuated,
            pb.POSITION_CONTROL,
            targetPosition=self.joint_value(opening),
            force=force * self.torque_per_newton,
            positionGain=FINGER_GAIN,
            maxVelocity=self.speed,
            physicsClientId=self.client,
        )


def links_below(body: int, client: int, link: int) -> list[int]:
    """`link` and every link that hangs below it in `body`."""
    n = pb.getNumJoints(body, physicsClientId=client)
    parent = {j: pb.getJointInfo(body, j, physicsClientId=client)[16] for j in range(n)}
    out = []
    for j in range(n):
        k = j
        while k >= 0 and k != link:
            k = parent[k]
        if k == link:
            out.append(j)
    return out


def pad_links(
    body: int, client: int, linkage: Linkage, T_world_grasp: np.ndarray, gripper: Gripper
) -> tuple[int, int]:
    """The links that hold the object: on each side, the finger link (one with collision
    geometry below a finger joint) nearest the pad centre, ±max_opening / 2 along x at the TCP
    depth in the grasp frame, with the fingers posed fully open and the grasp at T_world_grasp."""
    below = [
        k for k in linkage.links() if pb.getCollisionShapeData(body, k, physicsClientId=client)
    ]
    T_grasp_world = np.linalg.inv(T_world_grasp)
    half = gripper.max_opening / 2
    picked = []
    for side in (1.0, -1.0):
        pad = np.array([side * half, 0.0, gripper.tcp_depth])
        best, best_distance = -1, np.inf
        for link in below:
            lo, hi = pb.getAABB(body, link, physicsClientId=client)
            centre = T_grasp_world @ np.array([*((np.add(lo, hi)) / 2), 1.0])
            distance = float(np.linalg.norm(centre[:3] - pad))
            if distance < best_distance:
                best, best_distance = link, distance
        picked.append(best)
    return picked[0], picked[1]
