"""Settling a scene in simulation and storing the resting poses (authoring built-in scenes).

    python -m gracelang.sim.settle draft.toml out.toml [--seconds 3]

Objects are dropped from their draft poses and let come to rest; the written file then loads and
stays put, which is what the 'settles without moving' test checks.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

from gracelang.scenes import Scene, load_scene
from gracelang.scenes.writer import scene_to_toml
from gracelang.sim.world import SETTLE_STEPS, World


def settle_scene(scene: Scene, seconds: float = 3.0) -> Scene:
    """The scene with every object moved to where it comes to rest (robot left out)."""
    with World(scene, with_robot=False) as world:
        world.settle(int(seconds * SETTLE_STEPS))
        poses = world.object_poses()
    objects = tuple(dataclasses.replace(o, T_world_object=poses[o.name]) for o in scene.objects)
    return dataclasses.replace(scene, objects=objects)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("draft")
    parser.add_argument("out")
    parser.add_argument("--seconds", type=float, default=3.0)
    args = parser.parse_args(argv)
    scene = settle_scene(load_scene(args.draft), args.seconds)
    header = (
        f"Built-in scene '{scene.name}', settled from {args.draft} by\n"
        f"python -m gracelang.sim.settle (poses are resting poses; edit the draft instead)."
    )
    with open(args.out, "w") as f:
        f.write(scene_to_toml(scene, header))
    return 0


if __name__ == "__main__":
    sys.exit(main())
