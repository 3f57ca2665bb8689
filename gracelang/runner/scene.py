"""What `gracec scene NAME|PATH [--png FILE] [--grasps grasps.npz] [--check]` does, as a function.

A job of the runner (it joins scene files, the simulator and the renderer); the CLI parses the
arguments and prints the returned text; errors are GraceRuntimeError
subclasses (SceneError for a bad scene file, SimError for a bad grasps file), exit code 3.
"""

from __future__ import annotations

from pathlib import Path

from gracelang.scenes import describe_scene, load_scene
from gracelang.sim.render import load_grasps_npz, render_scene_png
from gracelang.sim.validate import check_scene


def scene_command(
    name_or_path: str | Path,
    png: str | Path | None = None,
    grasps: str | Path | None = None,
    check: bool = False,
) -> str:
    """Validate a scene, optionally check it in simulation and render it; the text to print."""
    scene = load_scene(name_or_path)
    lines = [describe_scene(scene)]
    if check:
        warnings = check_scene(scene).warnings
        lines += [f"  warning: {w}" for w in warnings] or ["  simulation check: ok"]
    if png is not None:
        transforms, scores = load_grasps_npz(grasps) if grasps is not None else (None, None)
        path = render_scene_png(scene, png, transforms, scores)
        drawn = f" with {len(transforms)} grasps" if transforms is not None else ""
        lines.append(f"  wrote {path}{drawn}")
    return "\n".join(lines)
