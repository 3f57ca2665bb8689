"""Batched SE(3) in torch and the one Panda hand model in the grasp frame.

`gripper` is plain numpy (the language's schemas read its dimensions without torch); `se3` and
`validate` load torch, so they are imported on first use.
"""

from gracelang.geometry.gripper import (
    MAX_OPENING,
    PREGRASP_DISTANCE,
    T_GRASP_PANDA_HAND,
    T_GRASP_TCP,
    TCP_OFFSET,
    HandBox,
    box_arrays,
    closing_region,
    hand_boxes,
)
from gracelang.lazy import lazy_exports

_LAZY = {"se3": "gracelang.geometry.se3", "require_grasps": "gracelang.geometry.validate"}

__all__ = [
    "MAX_OPENING",
    "PREGRASP_DISTANCE",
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


__getattr__ = lazy_exports(__name__, _LAZY, globals())
