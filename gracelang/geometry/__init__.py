"""Batched SE(3) in torch and the Panda hand model in the grasp frame."""

from gracelang.geometry import se3
from gracelang.geometry.gripper import (
    MAX_OPENING,
    T_GRASP_PANDA_HAND,
    T_GRASP_TCP,
    TCP_OFFSET,
    HandBox,
    box_arrays,
    closing_region,
    hand_boxes,
)
from gracelang.geometry.validate import require_grasps

__all__ = [
    "MAX_OPENING",
    "TCP_OFFSET",
    "T_GRASP_PANDA_HAND",
    "T_GRASP_TCP",
    "HandBox",
    "box_arrays",
    "closing_region",
    "hand_boxes",
    "require_grasps",
    "se3",
]
