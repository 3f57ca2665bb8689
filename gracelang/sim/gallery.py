"""Pictures of every built-in scene with executed grasps (the PNGs in docs/img).

    python -m gracelang.sim.gallery docs/img

Each scene's reference grasps and a few variations of them (shifted along the object, turned a
quarter round the approach axis, pushed too low) are executed with the Panda; the picture colours
each grasp by its outcome: blue lifted and held, red failed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from gracelang.scenes import builtin_scenes
from gracelang.sim.armsearch import translate
from gracelang.sim.execute import execute_grasp
from gracelang.sim.handgrasps import reference_grasps
from gracelang.sim.render import render_world_png, view_camera
from gracelang.sim.world import build_world

QUARTER = np.array([[0.0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])  # Rz(π/2)


def variations(T_world_grasp: np.ndarray) -> np.ndarray:
    """(V, 4, 4) the grasp, shifted along its y axis (along a handle), turned, and too low."""
    out = [T_world_grasp]
    out += [translate(T_world_grasp, (0, dy, 0)) for dy in (-0.06, -0.03, 0.03, 0.06)]
    out.append(T_world_grasp @ QUARTER)
    out.append(translate(T_world_grasp, (0, 0, 0.03)))  # 3 cm further in: into what is below
    return np.stack(out)


def scene_picture(name: str, folder: Path) -> tuple[Path, list[str]]:
    """Execute the scene's grasp variations and draw them; returns the PNG and the outcomes."""
    with build_world(name) as world:
        grasps, scores, lines = [], [], []
        for target in world.scene.targets:
            for reference in reference_grasps(name, target, world.object_pose(target)):
                for G in variations(reference):
                    outcome = execute_grasp(world, G, target)
                    grasps.append(G)
                    scores.append(1.0 if outcome.success else 0.0)
                    lines.append(f"{target}: {outcome.category} ({outcome.detail})")
        ok = int(sum(scores))
        title = f"{name}: {ok} of {len(scores)} grasps lifted (blue) / failed (red)"
        path = render_world_png(
            world,
            folder / f"scene_{name}.png",
            np.array(grasps).reshape(-1, 4, 4),
            np.array(scores),
            view_camera(world),
            title=title,
            score_range=(0.0, 1.0),
        )
    return path, lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--scenes", nargs="*", default=list(builtin_scenes()))
    args = parser.parse_args(argv)
    for name in args.scenes:
        path, lines = scene_picture(name, args.folder)
        print(path)
        for line in lines:
            print("   ", line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
