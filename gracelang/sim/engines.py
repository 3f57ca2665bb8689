"""The physics engines a floating-hand trial runs in, behind one interface.

`floating_lab(engine, obj, robot)` is a context manager with `trial(T_object_grasp)`,
`trials(T_object_grasps)` and `last_sink` (how deep the finger contacts sank when the last
trial closed [m]): gracelang.sim.floating.FloatingHand in PyBullet (the default, the labels
behind the shipped weights) or gracelang.sim.mujoco_hand.MujocoHand in MuJoCo (optional:
`pip install 'gracelang[mujoco]'`).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from gracelang.geometry.gripper import RobotLike
from gracelang.scenes.objects import PartedObject
from gracelang.sim.outcome import TrialOutcome

ENGINES = ("pybullet", "mujoco")
DEFAULT_ENGINE = ENGINES[0]


class FloatingLab(Protocol):
    """One object and a gripper in an engine; every trial starts from the same reset state."""

    last_sink: float

    def trial(self, T_object_grasp: np.ndarray) -> TrialOutcome: ...

    def trials(self, T_object_grasps: np.ndarray) -> list[TrialOutcome]: ...

    def close(self) -> None: ...

    def __enter__(self) -> FloatingLab: ...

    def __exit__(self, *exc: object) -> None: ...


def floating_lab(
    engine: str, obj: PartedObject | str, robot: RobotLike | None = None, **params: float
) -> FloatingLab:
    """The floating hand of `engine` (one of ENGINES) for `obj` and `robot`'s gripper."""
    if engine == "pybullet":
        from gracelang.sim.floating import FloatingHand

        return FloatingHand(obj, robot, **params)
    if engine == "mujoco":
        from gracelang.sim.mujoco_hand import MujocoHand

        return MujocoHand(obj, robot, **params)
    raise ValueError(f"engine must be one of {', '.join(ENGINES)}, not '{engine}'")
