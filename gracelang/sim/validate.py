"""Checking a scene in simulation: does it settle, is the robot clear, are the targets seen?

`load_scene` checks a file's form; `check_scene` builds the world and checks what only physics
and cameras can tell (a user's hand-written poses that float, overlap or hide the target).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.robots import DEFAULT_ROBOT, Robot
from gracelang.scenes import Scene, load_scene
from gracelang.sim.perception import perceive
from gracelang.sim.world import SETTLE_STEPS, World

MOVE_TOLERANCE = 0.01  # [m]
MIN_TARGET_POINTS = 50


@dataclass(frozen=True)
class SceneCheck:
    """What building a scene showed; `warnings` is empty for a good scene."""

    scene: Scene
    moved: dict[str, float]  # [m] how far each object moved from its file pose on settling
    robot_contacts: tuple[str, ...]  # what the arm touches at its home configuration
    target_points: dict[str, int]  # cloud points of each target seen by the default cameras

    @property
    def warnings(self) -> list[str]:
        out = [
            f"object '{name}' moved {d * 100:.1f} cm while settling; store resting poses "
            "(python -m gracelang.sim.settle DRAFT OUT)"
            for name, d in self.moved.items()
            if d > MOVE_TOLERANCE
        ]
        if self.robot_contacts:
            out.append("the robot at home touches " + ", ".join(self.robot_contacts))
        out += [
            f"target '{name}' is barely seen ({n} points); add [[camera]] tables"
            for name, n in self.target_points.items()
            if n < MIN_TARGET_POINTS
        ]
        return out


def check_scene(
    scene: Scene | str | Path, seconds: float = 1.0, robot: str | Path | Robot = DEFAULT_ROBOT
) -> SceneCheck:
    """Build the scene with `robot` (a shipped name, a description file or a `Robot`), let it
    settle `seconds` and look at each target."""
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    with World(scene, robot=robot) as world:
        world.settle(int(seconds * SETTLE_STEPS))
        moved = {
            o.name: float(
                np.linalg.norm(world.object_pose(o.name)[:3, 3] - o.T_world_object[:3, 3])
            )
            for o in scene.objects
        }
        names = world.body_names()
        assert world.robot is not None
        touching = world.robot.contacts(world.obstacle_bodies(), 0.0)
        contacts = tuple(sorted({names[h[0]] for h in touching}))
        world.reset()
        seen = {}
        for target in scene.targets:
            perception = perceive(world, target=target)
            seen[target] = int((perception.body_ids == world.objects[target].body).sum())
    return SceneCheck(scene, moved, contacts, seen)
