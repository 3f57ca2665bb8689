"""What `gracec scene NAME|PATH [--png FILE] [--grasps grasps.npz] [--check]` does, as a function.

A job of the runner (it joins scene files, the simulator and the renderer); the CLI parses the
arguments and prints the returned text; errors are GraceRuntimeError
subclasses (SceneError for a bad scene file, SimError for a bad grasps file), exit code 3.
"""

from __future__ import annotations

from pathlib import Path

from gracelang.robots import DEFAULT_ROBOT
from gracelang.scenes import describe_scene, load_scene
from gracelang.sim.render import load_grasps_npz, render_scene_png
from gracelang.sim.validate import check_scene


def scene_command(
    name_or_path: str | Path,
    png: str | Path | None = None,
    grasps: str | Path | None = None,
    check: bool = False,
    robot: str = DEFAULT_ROBOT,
) -> str:
    """Validate a scene, optionally check it in simulation with `robot` and render it (grasps
    drawn as its gripper); the text to print."""
    scene = load_scene(name_or_path)
    lines = [describe_scene(scene)]
    if check:
        warnings = check_scene(scene, robot=robot).warnings
        found = f"{len(warnings)} warning{'s' if len(warnings) > 1 else ''}" if warnings else "ok"
        lines.append(f"  simulation check with {robot}: {found}")
        lines += [f"  warning: {w}" for w in warnings]
    if png is not None:
        transforms, scores = load_grasps_npz(grasps) if grasps is not None else (None, None)
        path = render_scene_png(scene, png, transforms, scores, robot=robot)
        drawn = f" with {len(transforms)} grasps" if transforms is not None else ""
        lines.append(f"  wrote {path}{drawn}")
    return "\n".join(lines)
