"""A gripper in the grasp frame: +z approach, +x finger closing (docs/architecture.md).

`gripper_model(robot)` builds the boxes and regions of any robot description's gripper
(gracelang/robots); the module-level names are the default robot's, the Panda with its hand,
whose numbers (panda.toml) are measured on example-robot-data's panda.urdf, hand.stl and
finger.stl. The URDF `panda_hand` frame has its fingers along y: T_world_panda_hand =
T_world_grasp · Rz(-π/2), so grasp x = hand y and grasp y = -hand x.
`tests/geometry/test_gripper.py` checks that the boxes enclose the URDF's collision geometry.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.geometry.dimensions import (
    DEFAULT_PADDING,
    FINGER_LENGTH,
    FINGER_MOUNT,
    FINGER_THICKNESS,
    FINGER_WIDTH,
    FINGERTIP_DEPTH,
    MAX_OPENING,
    PAD_LENGTH,
    PAD_WIDTH,
    PREGRASP_DISTANCE,
    TCP_OFFSET,
)
from gracelang.robots import DEFAULT_ROBOT, Robot, resolve_robot

RobotLike = str | Path | Robot  # a shipped robot's name, a description file, a description

__all__ = [
    "DEFAULT",
    "DEFAULT_PADDING",
    "FINGERTIP_DEPTH",
    "FINGER_LENGTH",
    "FINGER_MOUNT",
    "FINGER_THICKNESS",
    "FINGER_WIDTH",
    "MAX_OPENING",
    "PAD_LENGTH",
    "PAD_WIDTH",
    "PALM_CENTER",
    "PALM_HALF_EXTENTS",
    "PREGRASP_DISTANCE",
    "R_GRASP_PANDA_HAND",
    "TCP_OFFSET",
    "T_GRASP_PANDA_HAND",
    "T_GRASP_TCP",
    "WRIST_CENTER",
    "WRIST_HALF_EXTENTS",
    "GripperModel",
    "HandBox",
    "RobotLike",
    "box_arrays",
    "closing_region",
    "finger_joint_positions",
    "finger_region",
    "gripper_model",
    "hand_boxes",
    "wrist_box",
]


@dataclass(frozen=True)
class HandBox:
    """An axis-aligned box of the hand in the grasp frame."""

    name: str
    center: np.ndarray  # (3,) [m]
    half_extents: np.ndarray  # (3,) [m]


def _inverse(T: np.ndarray) -> np.ndarray:
    """The inverse of a rigid transform (exact for exact rotations; no -0.0 entries)."""
    inverse = np.eye(4)
    inverse[:3, :3] = T[:3, :3].T
    inverse[:3, 3] = -(T[:3, :3].T @ T[:3, 3]) + 0.0
    return inverse


@dataclass(frozen=True)
class GripperModel:
    """One robot's gripper in the grasp frame: its numbers, boxes and regions (numpy).

    `wrist` is the arm's last link right behind the gripper, when the description gives it.
    """

    robot: Robot
    tcp_offset: float  # [m] gripper base to the TCP along +z
    finger_mount: float  # [m] gripper base to where the fingers start along +z
    fingertip_depth: float  # [m]
    finger_length: float  # [m] along +z
    finger_thickness: float  # [m] along x
    tip_thickness: float  # [m] along x, of what reaches beyond the open tips as they close
    finger_width: float  # [m] along y
    pad_width: float  # [m] along y
    pad_length: float  # [m] along z
    max_opening: float  # [m] between the pads
    min_opening: float  # [m] between the pads fully closed (a linkage may stop short of 0)
    pregrasp_distance: float  # [m]
    default_padding: float  # [m]
    palm_center: np.ndarray  # (3,) [m]
    palm_half_extents: np.ndarray  # (3,) [m]
    wrist_center: np.ndarray | None  # (3,) [m]
    wrist_half_extents: np.ndarray | None  # (3,) [m]
    T_grasp_base: np.ndarray  # (4, 4) the gripper base (URDF link) in the grasp frame
    T_grasp_tcp: np.ndarray  # (4, 4)

    def rise(self, opening: float | None = None) -> float:
        """[m] How far along +z the pads sit at `opening` (fully open by default) beyond where
        they sit fully open: 0 for parallel fingers; a linkage's pads move on an arc as they
        close (the description's opening curve gives their depth)."""
        opening = self.max_opening if opening is None else opening
        curve = np.array(self.robot.gripper.tcp_curve)
        o = float(np.clip(opening, curve[0, 0], self.max_opening))
        return float(np.interp(o, curve[:, 0], curve[:, 1])) - self.tcp_offset

    def hand_boxes(self, opening: float | None = None, padding: float = 0.0) -> tuple[HandBox, ...]:
        """Palm and both fingers posed at a given opening (distance between the finger pads)
        [m], fully open by default; below `min_opening` the fingers stay where they stop. These
        are the solid parts of the hand that must stay clear of the environment. A finger box
        reaches from its mount to its tip, which moves out along +z with the pads (`rise`)."""
        opening = self.max_opening if opening is None else opening
        if not 0.0 <= opening <= self.max_opening:
            raise ValueError(f"opening must be in [0, {self.max_opening}] m, got {opening}")
        length = self.finger_length + self.rise(opening)
        z_mid = self.finger_mount + length / 2
        finger_half = (
            np.array([self.finger_thickness / 2, self.finger_width / 2, length / 2]) + padding
        )
        x_finger = max(opening, self.min_opening) / 2 + self.finger_thickness / 2
        return (
            HandBox("palm", self.palm_center.copy(), self.palm_half_extents + padding),
            HandBox("finger_left", np.array([x_finger, 0.0, z_mid]), finger_half),
            HandBox("finger_right", np.array([-x_finger, 0.0, z_mid]), finger_half.copy()),
        )

    def closing_region(self, opening: float | None = None) -> HandBox:
        """The space between the pads (pad length and width): the object points the stability
        network looks at (it was trained with this box; `finger_region` is the whole
        fingers')."""
        opening = self.max_opening if opening is None else opening
        z_mid = self.fingertip_at(opening) - self.pad_length / 2
        return HandBox(
            "closing_region",
            np.array([0.0, 0.0, z_mid]),
            np.array([opening / 2, self.pad_width / 2, self.pad_length / 2]),
        )

    def finger_region(self, opening: float | None = None) -> HandBox:
        """The box the fingers sweep when they close from `opening`, over their whole length
        and width: where a grasp holds the object (the intention criterion's contact region,
        the analytic stability terms' fill and opposition)."""
        opening = self.max_opening if opening is None else opening
        length = self.finger_length + self.rise(opening)
        return HandBox(
            "finger_region",
            np.array([0.0, 0.0, self.finger_mount + length / 2]),
            np.array([opening / 2, self.finger_width / 2, length / 2]),
        )

    @property
    def grip_tip_depth(self) -> float:
        """[m] Base to the fingertips closed onto an object along +z: `fingertip_depth` moved
        by the pads' rise at the smallest opening. A linkage's tips move out as it closes, most
        onto the thin parts a pinch holds; this is where they then hold and what they must
        clear (the sampler's and the stability network's depths are taken from it). Parallel
        fingers: `fingertip_depth`."""
        return self.fingertip_depth + self.rise(self.min_opening)

    def closing_sweep(
        self, opening: float | None = None, padding: float = 0.0
    ) -> tuple[HandBox, ...]:
        """The space in front of the fingertips posed at `opening` (fully open by default)
        that they sweep as they close onto the thinnest object, grown by `padding`: per finger
        one box for each step of the opening curve, from the pad plane at its smaller opening to
        the tip's back (`tip_thickness` outwards) at its larger one, as deep as the tips reach
        over the step (the curve is linear between its points). Empty where the pads do not
        rise: parallel fingers sweep only the space between the pads, where the object is."""
        opening = self.max_opening if opening is None else opening
        base = self.fingertip_at(opening)
        steps = [o for o, _ in self.robot.gripper.tcp_curve if o < opening] + [opening]
        boxes: list[HandBox] = []
        for small, large in itertools.pairwise(steps):
            deep = max(self.fingertip_at(small), self.fingertip_at(large))
            if deep <= base:
                continue
            x0, x1 = small / 2, large / 2 + self.tip_thickness
            half = np.array([(x1 - x0) / 2, self.finger_width / 2, (deep - base) / 2]) + padding
            for side in (1.0, -1.0):
                center = np.array([side * (x0 + x1) / 2, 0.0, (base + deep) / 2])
                boxes.append(HandBox("closing_sweep", center, half.copy()))
        return tuple(boxes)

    def fingertip_at(self, opening: float | None = None) -> float:
        """[m] Base to the finger boxes' tips along +z with the pads at `opening` (fully open by
        default): the description's finger `mount_depth + length`, moved by `rise`."""
        return self.finger_mount + self.finger_length + self.rise(opening)

    def outline(self, opening: float | None = None) -> np.ndarray:
        """(4, 2, 3) [m] line segments that draw the hand in the grasp frame: the stem from the
        gripper base, the palm bar and the two fingers at `opening` (fully open by default)."""
        x = (self.max_opening if opening is None else opening) / 2
        z0, z1 = self.finger_mount, self.fingertip_at(opening)
        return np.array(
            [
                [[0, 0, 0], [0, 0, z0]],
                [[-x, 0, z0], [x, 0, z0]],
                [[-x, 0, z0], [-x, 0, z1]],
                [[x, 0, z0], [x, 0, z1]],
            ],
            dtype=float,
        )

    def wrist_box(self, padding: float = 0.0) -> HandBox | None:
        """The arm's wrist behind the hand, grown by `padding`; None if not described."""
        if self.wrist_center is None or self.wrist_half_extents is None:
            return None
        return HandBox("wrist", self.wrist_center.copy(), self.wrist_half_extents + padding)

    def box_arrays(
        self, opening: float | None = None, padding: float | None = None, wrist: bool = False
    ) -> tuple[np.ndarray, np.ndarray]:
        """Centres (K, 3) and half extents (K, 3) [m] of `hand_boxes` (and the wrist), for
        batched distance code."""
        padding = self.default_padding if padding is None else padding
        boxes = self.hand_boxes(opening, padding)
        extra = self.wrist_box(padding) if wrist else None
        boxes = boxes + ((extra,) if extra is not None else ())
        return np.stack([b.center for b in boxes]), np.stack([b.half_extents for b in boxes])

    def finger_joint_values(self, opening: float) -> dict[str, float]:
        """Every finger joint's URDF value for a pad-to-pad opening [m]: the actuated joint by
        the description's opening curve, the mimic joints from it."""
        curve = np.array(self.robot.gripper.opening_curve)
        o = float(np.clip(opening, 0.0, self.max_opening))
        q = float(np.interp(o, curve[:, 0], curve[:, 1]))
        return {
            j.name: q if j.mimic is None else j.multiplier * q + j.offset
            for j in self.robot.gripper.joints
        }


def _array(values: tuple[float, ...] | tuple[tuple[float, ...], ...]) -> np.ndarray:
    return np.array(values, dtype=np.float64)


def gripper_model(robot: RobotLike = DEFAULT_ROBOT) -> GripperModel:
    """The gripper model of a robot: a shipped name, a description file or a `Robot`."""
    described = resolve_robot(robot)
    g, wrist = described.gripper, described.arm.wrist
    T_grasp_tcp = np.eye(4)
    T_grasp_tcp[2, 3] = g.tcp_depth
    return GripperModel(
        robot=described,
        tcp_offset=g.tcp_depth,
        finger_mount=g.finger.mount_depth,
        fingertip_depth=g.fingertip_depth,
        finger_length=g.finger.length,
        finger_thickness=g.finger.thickness,
        tip_thickness=g.finger.tip_thickness or g.finger.thickness,
        finger_width=g.finger.width,
        pad_width=g.pad.width,
        pad_length=g.pad.length,
        max_opening=g.max_opening,
        min_opening=g.opening_curve[0][0],
        pregrasp_distance=g.pregrasp_distance,
        default_padding=g.collision_padding,
        palm_center=_array(g.palm.center),
        palm_half_extents=_array(g.palm.half_extents),
        wrist_center=None if wrist is None else _array(wrist.center),
        wrist_half_extents=None if wrist is None else _array(wrist.half_extents),
        T_grasp_base=_inverse(_array(g.T_base_grasp)),
        T_grasp_tcp=T_grasp_tcp,
    )


# The default robot (the Panda): the names every caller without a robot of its own reads.
DEFAULT = gripper_model(DEFAULT_ROBOT)
if DEFAULT.wrist_center is None or DEFAULT.wrist_half_extents is None:
    raise RuntimeError(f"{DEFAULT.robot.source}: arm.wrist is missing")
PALM_CENTER = DEFAULT.palm_center  # [m] grasp frame
PALM_HALF_EXTENTS = DEFAULT.palm_half_extents  # [m] grasp frame
# The wrist flange (panda_link7's collision mesh) right behind the hand, in the grasp frame.
# In a shelf it is what hits the board above when the hand reaches in (seen in simulation), so
# collision checks include it.
WRIST_CENTER = DEFAULT.wrist_center  # [m] grasp frame
WRIST_HALF_EXTENTS = DEFAULT.wrist_half_extents  # [m]
# Rotation that takes the grasp frame to the URDF panda_hand frame: R_world_hand = R_world_grasp @ R
T_GRASP_PANDA_HAND = DEFAULT.T_grasp_base
R_GRASP_PANDA_HAND = T_GRASP_PANDA_HAND[:3, :3].copy()  # Rz(-π/2)
T_GRASP_TCP = DEFAULT.T_grasp_tcp


def hand_boxes(opening: float = MAX_OPENING, padding: float = 0.0) -> tuple[HandBox, ...]:
    """The default gripper's `GripperModel.hand_boxes`."""
    return DEFAULT.hand_boxes(opening, padding)


def closing_region(opening: float = MAX_OPENING) -> HandBox:
    """The default gripper's `GripperModel.closing_region`."""
    return DEFAULT.closing_region(opening)


def finger_region(opening: float = MAX_OPENING) -> HandBox:
    """The default gripper's `GripperModel.finger_region`."""
    return DEFAULT.finger_region(opening)


def wrist_box(padding: float = 0.0) -> HandBox:
    """The default arm's wrist behind the hand (see WRIST_CENTER), grown by `padding`."""
    return HandBox("wrist", WRIST_CENTER.copy(), WRIST_HALF_EXTENTS + padding)


def box_arrays(
    opening: float = MAX_OPENING, padding: float = DEFAULT_PADDING, wrist: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """The default gripper's `GripperModel.box_arrays`."""
    return DEFAULT.box_arrays(opening, padding, wrist)


def finger_joint_positions(opening: float) -> float:
    """The default gripper's actuated finger joint value [m] for a pad-to-pad opening [m]."""
    return DEFAULT.finger_joint_values(opening)[DEFAULT.robot.gripper.joints[0].name]
