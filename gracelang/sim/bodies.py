"""Creating PyBullet bodies: the floor, fixtures made of boxes, and library objects."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as pb
from scipy.spatial.transform import Rotation

from gracelang.context import Box
from gracelang.scenes.objects import PartedObject
from gracelang.sim.assets import write_object_assets

OBJECT_FRICTION = 0.8
OBJECT_SPINNING_FRICTION, OBJECT_ROLLING_FRICTION = 0.002, 0.0005
FIXTURE_FRICTION = 0.6
PART_COLORS = {  # rgb per part name, so pictures show where handles are
    "handle": (0.25, 0.35, 0.75),
    "blade": (0.8, 0.8, 0.82),
    "head": (0.85, 0.55, 0.2),
    "body": (0.9, 0.85, 0.5),
    "shaft": (0.7, 0.7, 0.72),
    "neck": (0.4, 0.7, 0.4),
    "rim": (0.95, 0.7, 0.6),
}


def pose_to_pq(T: np.ndarray) -> tuple[list[float], list[float]]:
    """PyBullet position and (x, y, z, w) quaternion of a (4, 4) pose."""
    return list(T[:3, 3]), list(Rotation.from_matrix(T[:3, :3]).as_quat())


def pq_to_pose(position, quaternion) -> np.ndarray:
    """(4, 4) pose from a PyBullet position and quaternion."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(quaternion).as_matrix()
    T[:3, 3] = position
    return T


def body_pose(client: int, body: int) -> np.ndarray:
    """(4, 4) base pose of a body."""
    return pq_to_pose(*pb.getBasePositionAndOrientation(body, physicsClientId=client))


def object_pose(client: int, body: int, model: PartedObject) -> np.ndarray:
    """(4, 4) pose of a library object's own frame (bottom centre), not its centre of mass."""
    T_world_com = body_pose(client, body)
    T_world_com[:3, 3] -= T_world_com[:3, :3] @ model.center_of_mass
    return T_world_com


def add_floor(client: int, z: float) -> int:
    """A static ground plane at height z."""
    shape = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
    visual = pb.createVisualShape(
        pb.GEOM_BOX,
        halfExtents=[3, 3, 0.001],
        rgbaColor=[0.93, 0.93, 0.93, 1],
        physicsClientId=client,
    )
    body = pb.createMultiBody(0, shape, visual, basePosition=[0, 0, z], physicsClientId=client)
    pb.changeDynamics(body, -1, lateralFriction=FIXTURE_FRICTION, physicsClientId=client)
    return body


def add_boxes(client: int, boxes: tuple[Box, ...], color) -> int:
    """One static body made of boxes given in the world frame."""
    n = len(boxes)
    positions = [list(b.T_world_box[:3, 3]) for b in boxes]
    quats = [list(Rotation.from_matrix(b.T_world_box[:3, :3]).as_quat()) for b in boxes]
    halves = [list(b.half_extents) for b in boxes]
    shape = pb.createCollisionShapeArray(
        [pb.GEOM_BOX] * n,
        halfExtents=halves,
        collisionFramePositions=positions,
        collisionFrameOrientations=quats,
        physicsClientId=client,
    )
    visual = pb.createVisualShapeArray(
        [pb.GEOM_BOX] * n,
        halfExtents=halves,
        visualFramePositions=positions,
        visualFrameOrientations=quats,
        physicsClientId=client,
    )
    body = pb.createMultiBody(0, shape, visual, physicsClientId=client)
    pb.changeVisualShape(body, -1, rgbaColor=[*color, 1], physicsClientId=client)
    pb.changeDynamics(body, -1, lateralFriction=FIXTURE_FRICTION, physicsClientId=client)
    return body


def add_object(
    client: int,
    model: PartedObject,
    T_world_object: np.ndarray,
    folder: Path,
    stem: str,
    fixed: bool = False,
    color=None,
    mass: float | None = None,
    friction: float | None = None,
) -> int:
    """An object as a compound of convex hulls, each part coloured by its name.

    `mass` [kg] and `friction` default to the model's mass and the library's friction.
    """
    collision_file, visual_files = write_object_assets(model, folder, stem)
    shape = pb.createCollisionShape(pb.GEOM_MESH, fileName=collision_file, physicsClientId=client)
    visual = pb.createVisualShapeArray(
        [pb.GEOM_MESH] * len(visual_files), fileNames=visual_files, physicsClientId=client
    )
    # createMultiBody takes the link frame; getBasePositionAndOrientation reports the inertial
    # frame (centre of mass); `object_pose` converts back.
    position, quaternion = pose_to_pq(T_world_object)
    mass = 0.0 if fixed else (model.mass if mass is None else mass)
    body = pb.createMultiBody(
        mass,
        shape,
        visual,
        basePosition=position,
        baseOrientation=quaternion,
        baseInertialFramePosition=list(model.center_of_mass),
        physicsClientId=client,
    )
    for k, name in enumerate(model.visual_parts):
        rgb = color if color is not None else PART_COLORS.get(name, (0.6, 0.6, 0.6))
        pb.changeVisualShape(body, -1, shapeIndex=k, rgbaColor=[*rgb, 1], physicsClientId=client)
    pb.changeDynamics(
        body,
        -1,
        lateralFriction=OBJECT_FRICTION if friction is None else friction,
        spinningFriction=OBJECT_SPINNING_FRICTION,
        rollingFriction=OBJECT_ROLLING_FRICTION,
        physicsClientId=client,
    )
    if not fixed:  # resting clutter sleeps and costs nothing until touched
        pb.changeDynamics(
            body, -1, activationState=pb.ACTIVATION_STATE_ENABLE_SLEEPING, physicsClientId=client
        )
    return body
