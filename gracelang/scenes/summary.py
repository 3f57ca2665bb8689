"""A short text summary of a scene (what `gracec scene NAME` prints after validating it)."""

from __future__ import annotations

from collections import Counter

from gracelang.scenes.model import Scene


def describe_scene(scene: Scene) -> str:
    """Name, source, fixtures, objects by kind, targets and robot base, one item per line."""
    kinds = Counter(o.kind for o in scene.objects)
    base = scene.robot.T_world_base[:3, 3]
    lines = [
        f"scene {scene.name} ({scene.source})",
        *([f"  {scene.description}"] if scene.description else []),
        "  fixtures: " + (", ".join(f"{f.name} ({f.type})" for f in scene.fixtures) or "none"),
        f"  objects: {len(scene.objects)} ("
        + ", ".join(f"{n} {k}" for k, n in sorted(kinds.items()))
        + ")",
        "  targets: " + ", ".join(scene.targets),
        f"  robot base: [{base[0]:.3f}, {base[1]:.3f}, {base[2]:.3f}] m",
        f"  cameras: {len(scene.cameras) or 'default (4 round the target)'}",
    ]
    return "\n".join(lines)
