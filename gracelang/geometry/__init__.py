"""Batched SE(3) in torch and the gripper model in the grasp frame.

`gripper.gripper_model(robot)` builds any described robot's gripper boxes and regions (numpy);
`dimensions` holds the default robot's (the Panda's) numbers as plain floats, which the
language's schemas read without numpy, and `gripper`'s module-level names are its boxes;
`se3`, `validate` and `box_distance` are torch.
Every name loads on first use, so importing one module of this package loads no other.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    "se3": "gracelang.geometry.se3",
    "require_grasps": "gracelang.geometry.validate",
    **dict.fromkeys(
        ("MAX_OPENING", "PREGRASP_DISTANCE", "TCP_OFFSET"), "gracelang.geometry.dimensions"
    ),
    **dict.fromkeys(
        (
            "T_GRASP_PANDA_HAND",
            "T_GRASP_TCP",
            "GripperModel",
            "HandBox",
            "box_arrays",
            "closing_region",
            "finger_region",
            "gripper_model",
            "hand_boxes",
        ),
        "gracelang.geometry.gripper",
    ),
}
__all__ = [
    "MAX_OPENING",
    "PREGRASP_DISTANCE",
    "TCP_OFFSET",
    "T_GRASP_PANDA_HAND",
    "T_GRASP_TCP",
    "GripperModel",
    "HandBox",
    "box_arrays",
    "closing_region",
    "finger_region",
    "gripper_model",
    "hand_boxes",
    "require_grasps",
    "se3",
]

if TYPE_CHECKING:
    from gracelang.geometry import se3
    from gracelang.geometry.dimensions import MAX_OPENING, PREGRASP_DISTANCE, TCP_OFFSET
    from gracelang.geometry.gripper import (
        T_GRASP_PANDA_HAND,
        T_GRASP_TCP,
        GripperModel,
        HandBox,
        box_arrays,
        closing_region,
        finger_region,
        gripper_model,
        hand_boxes,
    )
    from gracelang.geometry.validate import require_grasps

__getattr__ = lazy_exports(__name__, _SOURCES, globals())
