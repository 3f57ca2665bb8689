"""A robot as data: an arm (a URDF chain) and a parallel-jaw gripper in gracelang's grasp frame.

Plain frozen dataclasses of floats and tuples (no numpy), so that the numbers a language schema
needs load without the numerical stack. Transforms are 4×4 row-major tuples. The grasp frame is
gracelang's (docs/architecture.md, Frames): +z the approach, +x the direction the fingers close
along, its origin on the gripper's base; the TCP lies `tcp_depth` along +z.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

Vector = tuple[float, float, float]
Transform = tuple[
    tuple[float, float, float, float],
    tuple[float, float, float, float],
    tuple[float, float, float, float],
    tuple[float, float, float, float],
]


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in the grasp frame: centre and half extents [m]."""

    center: Vector
    half_extents: Vector


@dataclass(frozen=True)
class ArmJoint:
    """A movable joint of the arm's chain, with its limits from the URDF."""

    name: str
    type: str  # revolute, continuous or prismatic
    lower: float  # [rad] or [m]
    upper: float
    velocity: float  # [rad/s] or [m/s]
    effort: float  # [N m] or [N]


@dataclass(frozen=True)
class Arm:
    """The serial chain from `base_link` to `tip_link` (the flange) and the gripper's mount."""

    urdf: Path
    srdf: Path | None
    base_link: str
    tip_link: str  # the flange: the gripper is mounted here, +z pointing away from the arm
    joints: tuple[ArmJoint, ...]  # the chain's movable joints, base to tip
    ready: tuple[float, ...]  # a well-conditioned configuration, one value per joint
    T_flange_gripper: Transform  # the gripper's base in the flange frame
    wrist: Box | None  # the arm's last link right behind the gripper, in the grasp frame
    reach: float  # [m] the chain's length from its first joint to the flange: an upper bound

    @property
    def dof(self) -> int:
        return len(self.joints)


@dataclass(frozen=True)
class FingerJoint:
    """A finger joint: its values open and closed; a mimic joint follows `mimic` as
    multiplier · q + offset (URDF `<mimic>`, which PyBullet ignores)."""

    name: str
    open: float
    closed: float
    mimic: str | None = None
    multiplier: float = 1.0
    offset: float = 0.0


@dataclass(frozen=True)
class Finger:
    """One finger as a box in the grasp frame, at the inner side of its pad [m]."""

    mount_depth: float  # along +z from the gripper base to where the finger starts
    length: float  # along +z, from there to the fingertip
    thickness: float  # along x, from the inner pad outwards
    width: float  # along y
    # along x, from the inner pad outwards, of the part that reaches beyond the open fingertips
    # as a linkage closes (the pad and what carries it): what sweeps the space in front of them
    tip_thickness: float | None = None  # None: `thickness`


@dataclass(frozen=True)
class Pad:
    """The contact pad at the fingertip, where the object is held [m]."""

    length: float  # along z, ending at the fingertip
    width: float  # along y


@dataclass(frozen=True)
class Gripper:
    """A parallel-jaw gripper in the grasp frame (+z approach, +x closing)."""

    urdf: Path | None  # None: a gripper made of boxes only
    base_link: str | None  # the link the mount places; its frame is the gripper's base
    T_base_grasp: Transform  # the grasp frame in the gripper base's frame
    tcp_depth: float  # [m] base to the TCP along +z
    fingertip_depth: float  # [m] base to the fingertips along +z
    max_opening: float  # [m] between the pads, fully open
    pregrasp_distance: float  # [m] back along -z from the grasp: where the approach starts
    collision_padding: float  # [m] added on every side of the boxes by collision checks
    closing_force: float  # [N] per finger
    finger: Finger
    pad: Pad
    palm: Box  # everything of the gripper that is not a finger
    joints: tuple[FingerJoint, ...]  # the actuated joint first, then its mimics
    opening_curve: tuple[tuple[float, float], ...]  # (opening [m], actuated joint value), sorted
    # (opening [m], TCP depth [m]) at the same openings: the pads' depth along +z as the fingers
    # close (a linkage's pads move on an arc; parallel fingers keep `tcp_depth`)
    tcp_curve: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Robot:
    """A robot description: where it came from, its arm and its gripper."""

    name: str
    summary: str
    source: Path  # the description file
    arm: Arm
    gripper: Gripper

    @property
    def reach(self) -> float:
        """[m] How far the TCP gets from the arm's first joint at most (link lengths summed)."""
        tcp = apply(self.arm.T_flange_gripper, self.tcp_in_base())
        return self.arm.reach + math.dist((0.0, 0.0, 0.0), tcp)

    def tcp_in_base(self) -> Vector:
        """The TCP in the gripper base's frame."""
        return apply(self.gripper.T_base_grasp, (0.0, 0.0, self.gripper.tcp_depth))


def rotation_rpy(roll: float, pitch: float, yaw: float) -> tuple[Vector, Vector, Vector]:
    """R = Rz(yaw) · Ry(pitch) · Rx(roll), the URDF convention, as rows."""
    cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return (
        (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        (-sp, cp * sr, cp * cr),
    )


def transform(rotation: tuple[Vector, Vector, Vector], xyz: Vector) -> Transform:
    """The 4×4 transform of a rotation (rows) and a translation."""
    r0, r1, r2 = rotation
    return (
        (r0[0], r0[1], r0[2], xyz[0]),
        (r1[0], r1[1], r1[2], xyz[1]),
        (r2[0], r2[1], r2[2], xyz[2]),
        (0.0, 0.0, 0.0, 1.0),
    )


def apply(T: Transform, point: Vector) -> Vector:
    """T · point."""
    x, y, z = point
    r0, r1, r2 = T[0], T[1], T[2]
    return (
        r0[0] * x + r0[1] * y + r0[2] * z + r0[3],
        r1[0] * x + r1[1] * y + r1[2] * z + r1[3],
        r2[0] * x + r2[1] * y + r2[2] * z + r2[3],
    )
