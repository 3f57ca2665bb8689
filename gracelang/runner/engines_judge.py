"""The chosen grasps of a run judged again by the floating hand of each physics engine.

`gracec bench engines` asks whether PyBullet and MuJoCo agree on the grasps the main job
chose. The arm is not modelled in MuJoCo, so the judge is the floating hand
(gracelang.sim.engines) on the target object alone, not the arm in the scene: the same convex
pieces, mass and friction as the scene's object, each grasp taken into the object's frame at
the settled pose the run planned on. Each judgement also says how deep the object reaches
between the pads (`depth`), where the engines' contact models part most on shallow pinches.
"""

from __future__ import annotations

from collections.abc import Sequence
from contextlib import ExitStack
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from gracelang.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from gracelang.sim.outcome import TrialOutcome


@dataclass(frozen=True)
class EngineJudgement:
    """One grasp's floating-hand outcome in every engine (`engines` order) and why they differ
    (gracelang.sim.engines.disagreement; None: they agree on held and on firm)."""

    engines: tuple[str, ...]
    outcomes: tuple[TrialOutcome, ...]
    cause: str | None
    depth: float  # [m] the object between the pads, from the fingertips towards the palm


def judge_in_engines(
    scene: str,
    target: str,
    T_world_target: np.ndarray,
    T_world_grasps: Sequence[np.ndarray],
    robot: str = DEFAULT_ROBOT,
) -> list[EngineJudgement]:
    """Each (4, 4) world grasp on `target` of `scene` (settled at `T_world_target`) judged by
    `robot`'s floating gripper in every engine of gracelang.sim.engines.ENGINES."""
    from gracelang import sim
    from gracelang.sim.decompose import object_model
    from gracelang.sim.engines import ENGINES, disagreement, floating_lab, pad_depth, surface

    spec = sim.load_scene(scene).object(target)
    if spec.source is not None and spec.source.urdf:
        raise sim.SimError(f"'{target}' is a URDF object: the floating hand has no model of it")
    model = object_model(spec)
    points = surface(model)
    T_object_world = np.linalg.inv(T_world_target)
    judged = []
    with ExitStack() as stack:
        labs = [
            stack.enter_context(
                floating_lab(engine, model, robot, mass=spec.mass, friction=spec.friction)
            )
            for engine in ENGINES
        ]
        for T in T_world_grasps:
            T_object_grasp = T_object_world @ np.asarray(T, dtype=float)
            outcomes = tuple(lab.trial(T_object_grasp) for lab in labs)
            cause = disagreement(outcomes, ENGINES)
            depth = pad_depth(points, T_object_grasp, robot)
            judged.append(EngineJudgement(ENGINES, outcomes, cause, depth))
    return judged
