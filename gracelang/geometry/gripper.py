"""The Panda hand in the grasp frame (DESIGN.md §4): +z approach, +x finger closing direction.

Numbers from the example-robot-data Panda collision meshes (hand.stl, finger.stl) and URDF:
fingers mounted 0.0584 m along the hand's z axis, TCP at 0.1034 m, stroke 0..0.04 m per finger.
The URDF `panda_hand` frame has its fingers along y: T_world_panda_hand = T_world_grasp · Rz(-π/2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TCP_OFFSET = 0.1034  # [m] hand base to the TCP, along +z
FINGER_MOUNT = 0.0584  # [m] hand base to the finger joint, along +z
FINGER_LENGTH = 0.0538  # [m] along +z
FINGER_THICKNESS = 0.0264  # [m] along x, from the inner pad outwards
FINGER_WIDTH = 0.021  # [m] along y
MAX_OPENING = 0.08  # [m] distance between the finger pads, fully open

# Rotation that takes the grasp frame to the URDF panda_hand frame: R_world_hand = R_world_grasp @ R
R_GRASP_PANDA_HAND = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # Rz(-π/2)
T_GRASP_PANDA_HAND = np.eye(4)
T_GRASP_PANDA_HAND[:3, :3] = R_GRASP_PANDA_HAND


@dataclass(frozen=True)
class HandBox:
    """An axis-aligned box of the hand in the grasp frame."""

    name: str
    center: np.ndarray  # (3,) [m]
    half_extents: np.ndarray  # (3,) [m]


def hand_boxes(opening: float = MAX_OPENING, padding: float = 0.0) -> tuple[HandBox, ...]:
    """Palm and both fingers at a given opening (distance between the finger pads) [m]."""
    z_mid = FINGER_MOUNT + FINGER_LENGTH / 2
    finger_half = np.array([FINGER_THICKNESS / 2, FINGER_WIDTH / 2, FINGER_LENGTH / 2]) + padding
    x_finger = opening / 2 + FINGER_THICKNESS / 2
    return (
        HandBox("palm", np.array([0.0, 0.0, 0.02]), np.array([0.104, 0.0316, 0.046]) + padding),
        HandBox("finger_left", np.array([x_finger, 0.0, z_mid]), finger_half),
        HandBox("finger_right", np.array([-x_finger, 0.0, z_mid]), finger_half),
    )
