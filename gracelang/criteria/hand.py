"""The gripper a hand-level criterion models: the context's robot's (`geometry.gripper_model`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from gracelang.errors import BackendError
from gracelang.geometry.gripper import GripperModel, gripper_model

if TYPE_CHECKING:
    from gracelang.context import Context

CACHE_KEY = "criteria.hand"


def context_hand(context: Context) -> GripperModel:
    """The gripper model of the context's robot, built once per context and description."""
    robot = context.robot_description
    cached = context.cache.get(CACHE_KEY)
    if cached is None or cached[0] is not robot:
        cached = (robot, gripper_model(robot))
        context.cache[CACHE_KEY] = cached
    return cached[1]


def hand_opening(backend: str, opening: float | None, hand: GripperModel) -> float:
    """The pad-to-pad opening [m] a criterion poses the hand at: `opening`, or the gripper's
    max opening when it is None; BackendError if the gripper does not open that wide."""
    if opening is None:
        return hand.max_opening
    if opening > hand.max_opening:
        raise BackendError(
            backend,
            f"opening {opening:g} m is wider than the {hand.robot.name} gripper opens "
            f"({hand.max_opening:g} m); leave it out for the gripper's max opening",
        )
    return float(opening)


def or_hand(value: float | None, hand_value: float) -> float:
    """A length parameter [m] as given, or the gripper's own when it was left out (None)."""
    return hand_value if value is None else float(value)


def pregrasp_distance(value: float | None, context: Context) -> float:
    """[m] the pre-grasp offset back along the approach: `value`, or the context robot's
    (the distance its executor starts the approach from) when it was left out."""
    return or_hand(value, context_hand(context).pregrasp_distance)
