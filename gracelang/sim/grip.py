"""How the object sits in the hand: its rise, rotation and slip in the grip, and firm success.

A trial that closed the hand reads the object's pose in the grip frame twice, at the end of
closing and at the end of the hold: T_grip_object = T_world_grip⁻¹ · T_world_object. The grip
frame is the TCP frame moved along its closing axis (x) to halfway between the two fingers
(`grip_frame`): the simulated finger joints are not coupled, so both fingers can shift
together along x with the object between them, which moves nothing in the grip. The change
between the two readings, Δ = T_grip_object(end) · T_grip_object(closed)⁻¹, is the object's
motion in the grip, expressed in the grip frame:

- rotation = angle(Δ) [rad]: how far the object turned in the grip (a tool pivoting about the
  pads' contact turns even where nothing slides);
- slip = |translation(Δ)| [m]: how far the object point that sat at the grip's centre when
  the hand closed has moved in the grip (a tool pulled through the pads slides);
- rise = the object's height gain over the hand's commanded one [fraction]; None where the
  motion commands no height gain (an extraction that only retreats, the floating hand's shake).

A grasp is a **firm success** when it is a success (held, gracelang.sim.execute) and its grip
is firm: rise ≥ FIRM_RISE (where measured), rotation < FIRM_ROTATION and slip < FIRM_SLIP.
These three numbers are the definition's one place.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FIRM_RISE = 0.9  # of the commanded lift
FIRM_ROTATION = float(np.radians(15.0))  # [rad] in the hand
FIRM_SLIP = 0.01  # [m] in the hand
MIN_LIFT = 0.001  # [m] a commanded height gain below this lifts nothing: rise is not measured


@dataclass(frozen=True)
class Grip:
    """The object's motion in the hand between the end of closing and the end of the hold."""

    rise: float | None  # object height gain / commanded hand height gain; None: nothing lifted
    rotation: float  # [rad] angle of the in-hand motion
    slip: float  # [m] translation of the in-hand motion, at the grip's centre

    @property
    def firm(self) -> bool:
        return not self.failures()

    def failures(self) -> list[str]:
        """The measurements past their threshold, e.g. ["turned 32°", "slid 2.9 cm"]."""
        found = []
        if self.rise is not None and self.rise < FIRM_RISE:
            found.append(f"rose {self.rise:.0%} of the lift")
        if self.rotation >= FIRM_ROTATION:
            found.append(f"turned {np.degrees(self.rotation):.0f}°")
        if self.slip >= FIRM_SLIP:
            found.append(f"slid {self.slip * 100:.1f} cm")
        return found


def grip_frame(T_world_tcp: np.ndarray, fingers_world: np.ndarray) -> np.ndarray:
    """(4, 4) T_world_grip: the TCP frame (4, 4) moved along its x (the closing axis) to the
    middle of the two finger links' origins `fingers_world` (2, 3) [m]."""
    x = T_world_tcp[:3, 0]
    shift = float(x @ (np.mean(fingers_world, axis=0) - T_world_tcp[:3, 3]))
    T_world_grip = T_world_tcp.copy()
    T_world_grip[:3, 3] += shift * x
    return T_world_grip


def in_hand(
    T_world_grip_closed: np.ndarray,
    T_world_object_closed: np.ndarray,
    T_world_grip_end: np.ndarray,
    T_world_object_end: np.ndarray,
    lift: float,
) -> Grip:
    """The Grip from the (4, 4) poses (grip frame, object) at the end of closing and at the end
    of the hold; `lift` [m] is the hand's commanded height gain between them."""
    T_closed = np.linalg.inv(T_world_grip_closed) @ T_world_object_closed
    T_end = np.linalg.inv(T_world_grip_end) @ T_world_object_end
    delta = T_end @ np.linalg.inv(T_closed)
    cos = (np.trace(delta[:3, :3]) - 1.0) / 2.0
    rotation = float(np.arccos(np.clip(cos, -1.0, 1.0)))
    slip = float(np.linalg.norm(delta[:3, 3]))
    gain = float(T_world_object_end[2, 3] - T_world_object_closed[2, 3])
    rise = gain / lift if lift >= MIN_LIFT else None
    return Grip(rise, rotation, slip)
