"""The Panda hand in the grasp frame: +z approach, +x finger closing (docs/architecture.md).

Numbers from the example-robot-data Panda (panda.urdf, meshes/collision/hand.stl, finger.stl):
the hand mesh spans x ∈ [-0.0316, 0.0316], y ∈ [-0.1040, 0.1004], z ∈ [-0.0259, 0.0660] in the
`panda_hand` frame; the fingers are mounted 0.0584 m along its z axis and slide along ±y by
0..0.04 m each; the finger collision pieces span 0..0.0264 m outwards from the pad, ±0.011 m
across and 0..0.0545 m along z; the TCP (`panda_hand_tcp`) sits 0.1034 m along z. The URDF
`panda_hand` frame has its fingers along y: T_world_panda_hand = T_world_grasp · Rz(-π/2), so
grasp x = hand y and grasp y = -hand x. `tests/geometry/test_gripper.py` checks that the boxes
below enclose the URDF's collision geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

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

__all__ = [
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
    "HandBox",
    "box_arrays",
    "closing_region",
    "finger_joint_positions",
    "finger_region",
    "hand_boxes",
    "wrist_box",
]

PALM_CENTER = np.array([-0.0018, 0.0, 0.0200])  # [m] grasp frame
PALM_HALF_EXTENTS = np.array([0.1022, 0.0317, 0.0460])  # [m] grasp frame
# The wrist flange (panda_link7's collision mesh) right behind the hand, in the grasp frame:
# x ∈ [-0.054, 0.088], y ∈ [-0.044, 0.044], z ∈ [-0.055, 0]. In a shelf it is what hits the
# board above when the hand reaches in (seen in simulation), so collision checks include it.
WRIST_CENTER = np.array([0.0170, 0.0, -0.0275])  # [m] grasp frame
WRIST_HALF_EXTENTS = np.array([0.0710, 0.0440, 0.0275])  # [m]

# Rotation that takes the grasp frame to the URDF panda_hand frame: R_world_hand = R_world_grasp @ R
R_GRASP_PANDA_HAND = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # Rz(-π/2)
T_GRASP_PANDA_HAND = np.eye(4)
T_GRASP_PANDA_HAND[:3, :3] = R_GRASP_PANDA_HAND
T_GRASP_TCP = np.eye(4)
T_GRASP_TCP[2, 3] = TCP_OFFSET


@dataclass(frozen=True)
class HandBox:
    """An axis-aligned box of the hand in the grasp frame."""

    name: str
    center: np.ndarray  # (3,) [m]
    half_extents: np.ndarray  # (3,) [m]


def hand_boxes(opening: float = MAX_OPENING, padding: float = 0.0) -> tuple[HandBox, ...]:
    """Palm and both fingers at a given opening (distance between the finger pads) [m].

    These are the solid parts of the hand that must stay clear of the environment.
    """
    if not 0.0 <= opening <= MAX_OPENING:
        raise ValueError(f"opening must be in [0, {MAX_OPENING}] m, got {opening}")
    z_mid = FINGER_MOUNT + FINGER_LENGTH / 2
    finger_half = np.array([FINGER_THICKNESS / 2, FINGER_WIDTH / 2, FINGER_LENGTH / 2]) + padding
    x_finger = opening / 2 + FINGER_THICKNESS / 2
    return (
        HandBox("palm", PALM_CENTER.copy(), PALM_HALF_EXTENTS + padding),
        HandBox("finger_left", np.array([x_finger, 0.0, z_mid]), finger_half),
        HandBox("finger_right", np.array([-x_finger, 0.0, z_mid]), finger_half.copy()),
    )


def closing_region(opening: float = MAX_OPENING) -> HandBox:
    """The space between the rubber pads (pad length and width): the object points the stability
    network looks at (it was trained with this box; `finger_region` is the whole fingers')."""
    z_mid = FINGER_MOUNT + FINGER_LENGTH - PAD_LENGTH / 2
    return HandBox(
        "closing_region",
        np.array([0.0, 0.0, z_mid]),
        np.array([opening / 2, PAD_WIDTH / 2, PAD_LENGTH / 2]),
    )


def finger_region(opening: float = MAX_OPENING) -> HandBox:
    """The box the fingers sweep when they close from `opening`, over their whole length and
    width: where a grasp holds the object (the intention criterion's contact region, the
    analytic stability terms' fill and opposition)."""
    return HandBox(
        "finger_region",
        np.array([0.0, 0.0, FINGER_MOUNT + FINGER_LENGTH / 2]),
        np.array([opening / 2, FINGER_WIDTH / 2, FINGER_LENGTH / 2]),
    )


def wrist_box(padding: float = 0.0) -> HandBox:
    """The wrist flange behind the hand (see WRIST_CENTER), grown by `padding`."""
    return HandBox("wrist", WRIST_CENTER.copy(), WRIST_HALF_EXTENTS + padding)


def box_arrays(
    opening: float = MAX_OPENING, padding: float = DEFAULT_PADDING, wrist: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Centres (K, 3) and half extents (K, 3) [m] of `hand_boxes` (and the wrist), for batched
    distance code."""
    boxes = hand_boxes(opening, padding) + ((wrist_box(padding),) if wrist else ())
    return np.stack([b.center for b in boxes]), np.stack([b.half_extents for b in boxes])


def finger_joint_positions(opening: float) -> float:
    """The URDF finger joint value [m] (each finger, mimic) for a pad-to-pad opening [m]."""
    return float(np.clip(opening / 2, 0.0, MAX_OPENING / 2))
