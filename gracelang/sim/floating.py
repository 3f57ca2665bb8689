"""Floating-hand trials for fast stability labels (as ACRONYM's labeller does).

A robot's gripper alone (the Panda hand by default; gracelang.sim.hands builds any described
one), held by a constraint, is put at the pre-grasp, moved straight in, closed
on the object floating in zero gravity, then gravity comes on and the hand shakes; the grasp is
stable if the object is still between the fingers afterwards. The outcome's `grip` is how the
object moved in the grip from the end of closing to the end of the shake (gracelang.sim.grip;
no rise: the shake lifts nothing), so a label can also ask for a firm success.
"""

from __future__ import annotations

import shutil
import tempfile
import time
import weakref
from dataclasses import replace
from pathlib import Path

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import DEFAULT, RobotLike, gripper_model
from gracelang.scenes.objects import PartedObject, make_object
from gracelang.sim import bodies, grip
from gracelang.sim.armsearch import translate
from gracelang.sim.execute import HELD_DISTANCE
from gracelang.sim.hands import load_hand
from gracelang.sim.outcome import GRASP_FAILURE, SIM_ERROR, SUCCESS, TrialOutcome
from gracelang.sim.robot import grip_pads
from gracelang.sim.world import TIME_STEP, reset_physics

CLOSE_STEPS, SHAKE_STEPS = 50, 96  # at 240 Hz
SHAKE_AMPLITUDE = 0.02  # [m] along the approach axis and world z
SHAKE_ANGLE = 0.35  # [rad] about the closing axis
SHAKE_FREQUENCY = 2.5  # [Hz]
PENETRATION = 0.002  # [m] allowed while moving in
APPROACH_CHECKS = 6  # poses checked from the pre-grasp to the grasp, both included


def approach_poses(
    T_object_grasp: np.ndarray, T_grasp_body: np.ndarray, back: float
) -> list[np.ndarray]:
    """The hand body's poses (4, 4) straight in from the pre-grasp `back` [m] behind the grasp
    to the grasp, where every engine checks the approach kinematically."""
    return [
        translate(T_object_grasp, (0, 0, -back * (1 - s))) @ T_grasp_body
        for s in np.linspace(0.0, 1.0, APPROACH_CHECKS)
    ]


def shaken_pose(T_hand: np.ndarray, t: float, R_grasp_body: np.ndarray) -> np.ndarray:
    """The hand body's pose at time t [s] of the shake from its grasp pose T_hand (4, 4): along
    the approach and world z, turned about the closing axis (grasp x), both by the grasp
    frame's axes in the body's frame (R_grasp_body)."""
    approach = R_grasp_body.T @ np.array([0.0, 0.0, 1.0])  # grasp +z in the body
    phase = np.sin(2 * np.pi * SHAKE_FREQUENCY * t)
    T = translate(T_hand, approach * (SHAKE_AMPLITUDE * phase))
    T[2, 3] += SHAKE_AMPLITUDE * np.cos(2 * np.pi * SHAKE_FREQUENCY * t)
    c, s = np.cos(SHAKE_ANGLE * phase), np.sin(SHAKE_ANGLE * phase)
    R = np.eye(4)
    R[:3, :3] = R_grasp_body.T @ np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ R_grasp_body
    return T @ R


class FloatingHand:
    """One object and a robot's gripper (`robot`: a shipped name, a description file or a
    description; the Panda by default) in their own DIRECT client, rebuilt exactly per trial.
    `mass` [kg] and `friction` (lateral) are a scene object's own, where it sets them; by
    default the model's mass and the library's friction, as in a world."""

    def __init__(
        self,
        obj: PartedObject | str,
        robot: RobotLike | None = None,
        *,
        mass: float | None = None,
        friction: float | None = None,
        **params: float,
    ):
        self.model = make_object(obj, **params) if isinstance(obj, str) else obj
        self.mass, self.friction = mass, friction
        self.gripper = DEFAULT if robot is None else gripper_model(robot)
        self.client = pb.connect(pb.DIRECT)
        self._folder = Path(tempfile.mkdtemp(prefix="gracelang_hand_"))
        # the generated assets go even if the object is never closed (also at interpreter exit)
        weakref.finalize(self, shutil.rmtree, self._folder, ignore_errors=True)
        self._R_grasp_body = self.gripper.T_grasp_base[:3, :3]
        self.last_sink = 0.0  # [m] the deepest finger contact when the last trial closed
        self._build()

    def _build(self) -> None:
        """A fresh client state per trial: no contact cache survives from the previous one."""
        c = self.client
        reset_physics(c)
        self.object = bodies.add_object(
            c, self.model, np.eye(4), self._folder, "object", mass=self.mass, friction=self.friction
        )
        pb.changeDynamics(
            self.object, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c
        )
        self._hand = load_hand(c, self.gripper, self._folder)
        self.hand = self._hand.body
        self._T_com_body = np.linalg.inv(self._hand.T_body_com)
        grip_pads(self.hand, self._hand.finger_links, c)
        self.constraint = pb.createConstraint(
            self.hand,
            -1,
            -1,
            -1,
            pb.JOINT_FIXED,
            [0, 0, 0],
            [0, 0, 0],
            [0, 0, 1],
            physicsClientId=c,
        )

    def _place(self, T_object_hand: np.ndarray, teleport: bool) -> None:
        # PyBullet places a base by its inertial frame, `T_body_com` from the body's frame.
        position, quaternion = bodies.pose_to_pq(T_object_hand @ self._hand.T_body_com)
        if teleport:
            pb.resetBasePositionAndOrientation(
                self.hand, position, quaternion, physicsClientId=self.client
            )
        pb.changeConstraint(
            self.constraint, position, quaternion, maxForce=400, physicsClientId=self.client
        )

    def _penetrating(self) -> bool:
        points = pb.getClosestPoints(self.hand, self.object, 0.0, physicsClientId=self.client)
        return any(p[8] < -PENETRATION for p in points)

    def trial(self, T_object_grasp: np.ndarray) -> TrialOutcome:
        """Label one grasp (4, 4), given in the object frame (bottom centre, as the library)."""
        start = time.perf_counter()
        try:
            outcome = self._run(np.asarray(T_object_grasp, dtype=float))
        except pb.error as e:
            outcome = TrialOutcome.failed(SIM_ERROR, f"PyBullet failed: {e}", {})
        outcome.timings["total"] = time.perf_counter() - start
        return outcome

    def _run(self, T_object_grasp: np.ndarray) -> TrialOutcome:
        c = self.client
        self._build()
        pb.setGravity(0, 0, 0, physicsClientId=c)
        self._hand.open()
        T_grasp_body, back = self._hand.T_grasp_body, self.gripper.pregrasp_distance
        for T in approach_poses(T_object_grasp, T_grasp_body, back):
            self._place(T, teleport=True)
            if self._penetrating():
                return TrialOutcome.failed(GRASP_FAILURE, "collision on the approach", {})
        T_hand = T_object_grasp @ T_grasp_body
        self._hand.close()
        for _ in range(CLOSE_STEPS):
            pb.stepSimulation(physicsClientId=c)
        closed = self._in_hand()
        self.last_sink = self._finger_sink()
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        for k in range(SHAKE_STEPS):
            self._place(shaken_pose(T_hand, k * TIME_STEP, self._R_grasp_body), teleport=False)
            pb.stepSimulation(physicsClientId=c)
        return replace(self._verdict(), grip=grip.in_hand(*closed, *self._in_hand(), 0.0))

    def _finger_sink(self) -> float:
        """[m] how deep the finger contacts sink into the object, the deepest of them."""
        depths = [
            -p[8]
            for link in self._hand.finger_links
            for p in pb.getContactPoints(
                self.hand, self.object, link, -1, physicsClientId=self.client
            )
        ]
        return max([0.0, *depths])

    def _in_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """(T_world_grip, T_world_object), each (4, 4): what gracelang.sim.grip compares."""
        c = self.client
        T_world_hand = bodies.body_pose(c, self.hand) @ self._T_com_body
        T_world_tcp = (
            T_world_hand @ np.linalg.inv(self._hand.T_grasp_body) @ self.gripper.T_grasp_tcp
        )
        fingers = [
            pb.getLinkState(self.hand, link, physicsClientId=c)[4]
            for link in self._hand.finger_links
        ]
        return grip.grip_frame(T_world_tcp, np.array(fingers)), bodies.body_pose(c, self.object)

    def _verdict(self) -> TrialOutcome:
        for link in self._hand.finger_links:
            if not pb.getClosestPoints(
                self.hand, self.object, HELD_DISTANCE, link, physicsClientId=self.client
            ):
                return TrialOutcome.failed(GRASP_FAILURE, "dropped during the shake", {})
        return TrialOutcome(True, SUCCESS, "held through the shake", {})

    def trials(self, T_object_grasps: np.ndarray) -> list[TrialOutcome]:
        """Label a batch (B, 4, 4) of grasps, each from the same reset state."""
        return [self.trial(T) for T in np.asarray(T_object_grasps, dtype=float).reshape(-1, 4, 4)]

    def close(self) -> None:
        if self.client >= 0:
            if pb.isConnected(physicsClientId=self.client):
                pb.disconnect(physicsClientId=self.client)
            self.client = -1
            shutil.rmtree(self._folder, ignore_errors=True)

    def __enter__(self) -> FloatingHand:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def floating_hand_trial(
    obj: PartedObject | str,
    T_object_grasp: np.ndarray,
    robot: RobotLike | None = None,
    **params: float,
) -> TrialOutcome:
    """One floating-hand stability label for an object kind (or model) and a grasp on it."""
    with FloatingHand(obj, robot, **params) as lab:
        return lab.trial(T_object_grasp)
