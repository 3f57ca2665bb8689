"""The physics engines a floating-hand trial runs in, behind one interface.

`floating_lab(engine, obj, robot)` is a context manager with `trial(T_object_grasp)`,
`trials(T_object_grasps)` and `last_sink` (how deep the finger contacts sank when the last
trial closed [m]): gracelang.sim.floating.FloatingHand in PyBullet (the default, the labels
behind the shipped weights) or gracelang.sim.mujoco_hand.MujocoHand in MuJoCo (optional:
`pip install 'gracelang[mujoco]'`).

`disagreement(outcomes)` says why the engines judged one grasp differently: the approach (a
collision in one engine only), held (dropped in one) or firm (which measurement is past its
threshold in which engine); benchmarks/bench_engines.py and `gracec bench engines` count them.
`pad_depth` says how deep a grasp's object reaches between the pads: the engines part most on
shallow pinches.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from gracelang.geometry.gripper import DEFAULT, RobotLike, gripper_model
from gracelang.scenes.objects import PartedObject
from gracelang.sim.outcome import TrialOutcome

ENGINES = ("pybullet", "mujoco")
DEFAULT_ENGINE = ENGINES[0]
SURFACE_POINTS = 20_000  # samples of an object's surface that `pad_depth` looks at


class FloatingLab(Protocol):
    """One object and a gripper in an engine; every trial starts from the same reset state."""

    last_sink: float

    def trial(self, T_object_grasp: np.ndarray) -> TrialOutcome: ...

    def trials(self, T_object_grasps: np.ndarray) -> list[TrialOutcome]: ...

    def close(self) -> None: ...

    def __enter__(self) -> FloatingLab: ...

    def __exit__(self, *exc: object) -> None: ...


def floating_lab(
    engine: str,
    obj: PartedObject | str,
    robot: RobotLike | None = None,
    *,
    mass: float | None = None,
    friction: float | None = None,
    **params: float,
) -> FloatingLab:
    """The floating hand of `engine` (one of ENGINES) for `obj` and `robot`'s gripper; `mass`
    [kg] and `friction` are a scene object's own (default: the model's and the library's)."""
    if engine == "pybullet":
        from gracelang.sim.floating import FloatingHand

        return FloatingHand(obj, robot, mass=mass, friction=friction, **params)
    if engine == "mujoco":
        from gracelang.sim.mujoco_hand import MujocoHand

        return MujocoHand(obj, robot, mass=mass, friction=friction, **params)
    raise ValueError(f"engine must be one of {', '.join(ENGINES)}, not '{engine}'")


def disagreement(outcomes: Sequence[TrialOutcome], engines: Sequence[str] = ENGINES) -> str | None:
    """Why two engines' outcomes of one grasp (in `engines` order) differ on held or on firm,
    e.g. "held: in pybullet only" or "firm: in mujoco only; turned in pybullet" (None: they
    agree on both)."""
    a, b = outcomes
    if a.success == b.success and a.firm == b.firm:
        return None
    collided = [e for e, o in zip(engines, outcomes, strict=True) if "collision" in o.detail]
    if len(collided) == 1:
        return f"approach: a collision in {collided[0]} only"
    if a.success != b.success:
        return f"held: in {engines[0] if a.success else engines[1]} only"
    firm, loose = (0, 1) if a.firm else (1, 0)
    grip = outcomes[loose].grip
    failed = ", ".join(f.split()[0] for f in grip.failures()) if grip else "no grip"
    return f"firm: in {engines[firm]} only; {failed} in {engines[loose]}"


def surface(obj: PartedObject, count: int = SURFACE_POINTS) -> np.ndarray:
    """(count, 3) points [m] on the object's surface, in its frame (the same ones every call)."""
    import trimesh

    return np.asarray(trimesh.sample.sample_surface(obj.mesh, count, seed=0)[0])


def pad_depth(
    points: np.ndarray, T_object_grasp: np.ndarray, robot: RobotLike | None = None
) -> float:
    """[m] How far the object's surface `points` (N, 3, in its frame; `surface`) reach from the
    fingertips towards the palm between `robot`'s pads for the grasp (4, 4) in the object
    frame: within the pads' width and the full opening, from the tips closed onto an object
    (`grip_tip_depth`: a linkage's tips move out as it closes); 0: nothing between them. A fork
    pinched by the last 3 mm of the pads has 0.003."""
    gripper = DEFAULT if robot is None else gripper_model(robot)
    T_grasp_object = np.linalg.inv(T_object_grasp)
    local = points @ T_grasp_object[:3, :3].T + T_grasp_object[:3, 3]
    region = gripper.closing_region()
    tip = gripper.grip_tip_depth
    lateral = np.all(np.abs(local[:, :2] - region.center[:2]) <= region.half_extents[:2], axis=1)
    inside = local[lateral & (local[:, 2] <= tip), 2]
    return float(tip - inside.min()) if len(inside) else 0.0
