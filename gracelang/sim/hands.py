"""A gripper alone as a PyBullet body, for floating-hand trials (gracelang.sim.floating).

Three builders, one interface (`Hand`):

- the Panda hand: pybullet_data's hand URDF with its two prismatic fingers (the hand the
  shipped stability weights' labels were made with);
- any gripper with a URDF: its `base_link` and every link below (robot_urdf.write_gripper_urdf),
  the fingers driven as the arm executor drives them (gracelang.sim.linkage: mimic joints by
  gear constraints);
- a gripper described by boxes alone: the palm box and two finger boxes on prismatic joints
  along the closing axis, in the grasp frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import DEFAULT, GripperModel
from gracelang.sim._quiet import quiet_stdout
from gracelang.sim.assets import write_hand_urdf
from gracelang.sim.bodies import pq_to_pose
from gracelang.sim.execute import CLOSE_FORCE
from gracelang.sim.linkage import Linkage, pad_links
from gracelang.sim.robot import FINGER_OPEN
from gracelang.sim.robot_urdf import write_gripper_urdf

PANDA_FINGERS = (0, 1)  # joint and link indices in the Panda hand URDF
BOX_PALM_MASS, BOX_FINGER_MASS = 0.7, 0.02  # [kg]


@dataclass
class Hand:
    """A loaded floating gripper: its body, the two links that hold the object, and how to
    open and close it. `T_grasp_body` places the body's frame (its base link's URDF origin) in
    the grasp frame; `T_body_com` is where PyBullet puts the base (its inertial frame)."""

    body: int
    client: int
    finger_links: tuple[int, int]
    T_grasp_body: np.ndarray
    T_body_com: np.ndarray
    linkage: Linkage | None = None  # a described URDF gripper's finger joints
    joints: tuple[int, ...] = field(default=PANDA_FINGERS)  # fingers driven one by one
    open_value: float = FINGER_OPEN  # per finger joint, fully open
    closed_value: float = 0.0
    force: float = CLOSE_FORCE  # [N] per finger

    def open(self) -> None:
        """Teleport the fingers fully open."""
        if self.linkage is not None:
            self.linkage.set_opening(float(self.linkage.opening_curve.max()))
            return
        for j in self.joints:
            pb.resetJointState(self.body, j, self.open_value, physicsClientId=self.client)

    def close(self) -> None:
        """Drive the fingers closed with the gripper's closing force."""
        if self.linkage is not None:
            self.linkage.command(0.0, self.force)
            return
        pb.setJointMotorControlArray(
            self.body,
            list(self.joints),
            pb.POSITION_CONTROL,
            targetPositions=[self.closed_value] * len(self.joints),
            forces=[self.force] * len(self.joints),
            positionGains=[0.05] * len(self.joints),
            physicsClientId=self.client,
        )


def load_hand(client: int, gripper: GripperModel, folder: Path) -> Hand:
    """The floating body of `gripper` in `client` (URDFs written into `folder`)."""
    g = gripper.robot.gripper
    if g == DEFAULT.robot.gripper:
        body = pb.loadURDF(write_hand_urdf(folder), [0, 0, 1], physicsClientId=client)
        return Hand(body, client, PANDA_FINGERS, DEFAULT.T_grasp_base, np.eye(4))
    if g.urdf is None:
        return _box_hand(client, gripper)
    with quiet_stdout():  # the importer's warnings about the URDF's details
        body = pb.loadURDF(
            str(write_gripper_urdf(gripper.robot, folder)), [0, 0, 1], physicsClientId=client
        )
    joints = {
        pb.getJointInfo(body, j, physicsClientId=client)[1].decode(): j
        for j in range(pb.getNumJoints(body, physicsClientId=client))
    }
    linkage = Linkage(body, client, g, joints)
    info = pb.getDynamicsInfo(body, -1, physicsClientId=client)
    T_body_com = pq_to_pose(info[3], info[4])
    linkage.set_opening(g.max_opening)
    T_world_com = pq_to_pose(*pb.getBasePositionAndOrientation(body, physicsClientId=client))
    T_world_grasp = T_world_com @ np.linalg.inv(T_body_com) @ np.linalg.inv(gripper.T_grasp_base)
    fingers = pad_links(body, client, linkage, T_world_grasp, g)
    return Hand(
        body, client, fingers, gripper.T_grasp_base, T_body_com, linkage, force=g.closing_force
    )


def _box_hand(client: int, gripper: GripperModel) -> Hand:
    """Palm and fingers as boxes; the body's frame is the grasp frame, each finger's joint
    value its pad's distance from the centre [m]."""
    palm = pb.createCollisionShape(
        pb.GEOM_BOX,
        halfExtents=list(gripper.palm_half_extents),
        collisionFramePosition=list(gripper.palm_center),
        physicsClientId=client,
    )
    half = [gripper.finger_thickness / 2, gripper.finger_width / 2, gripper.finger_length / 2]
    left, right = (
        pb.createCollisionShape(
            pb.GEOM_BOX,
            halfExtents=half,
            collisionFramePosition=[side * half[0], 0, 0],
            physicsClientId=client,
        )
        for side in (1.0, -1.0)
    )
    z_mid = gripper.finger_mount + gripper.finger_length / 2
    body = pb.createMultiBody(
        baseMass=BOX_PALM_MASS,
        baseCollisionShapeIndex=palm,
        basePosition=[0, 0, 1],
        baseInertialFramePosition=[0, 0, 0],
        linkMasses=[BOX_FINGER_MASS] * 2,
        linkCollisionShapeIndices=[left, right],
        linkVisualShapeIndices=[-1, -1],
        linkPositions=[[0, 0, z_mid], [0, 0, z_mid]],
        linkOrientations=[[0, 0, 0, 1]] * 2,
        linkInertialFramePositions=[[half[0], 0, 0], [-half[0], 0, 0]],
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2,
        linkParentIndices=[0, 0],
        linkJointTypes=[pb.JOINT_PRISMATIC] * 2,
        linkJointAxis=[[1, 0, 0], [-1, 0, 0]],
        physicsClientId=client,
    )
    return Hand(
        body,
        client,
        (0, 1),
        np.eye(4),
        np.eye(4),
        joints=(0, 1),
        open_value=gripper.max_opening / 2,
        closed_value=gripper.min_opening / 2,
        force=gripper.robot.gripper.closing_force,
    )
