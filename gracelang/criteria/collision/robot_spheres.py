"""The arm spheres of any robot description: the shipped ones for the Panda's arm, else spheres
fitted to the chain's collision meshes on first use and kept on disk by the arm's content hash."""

from __future__ import annotations

import functools
import json
import os
from pathlib import Path

from gracelang.criteria.collision import arm_spheres
from gracelang.criteria.collision.arm_spheres import ArmSpheres
from gracelang.criteria.collision.fit_arm_spheres import fit_robot
from gracelang.robots import Robot, file_hash, resolve_robot


def cache_dir() -> Path:
    """Where spheres fitted to a robot's meshes are kept: `$GRACELANG_CACHE/arm_spheres`, else
    `$XDG_CACHE_HOME/gracelang/arm_spheres` (`~/.cache` without it)."""
    root = os.environ.get("GRACELANG_CACHE")
    if root:
        return Path(root) / "arm_spheres"
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "gracelang" / "arm_spheres"


@functools.lru_cache(maxsize=8)
def for_robot(robot: Robot) -> ArmSpheres:
    """The arm spheres of a robot description: the shipped ones for the Panda's arm, else
    spheres fitted to the chain's collision meshes (`fit_arm_spheres.fit_robot`, seconds),
    kept in `cache_dir()` under the arm's `file_hash` so that they are fitted once."""
    digest = file_hash(robot, "arm")
    if digest == file_hash(resolve_robot("panda"), "arm"):
        return arm_spheres.load()
    path = cache_dir() / f"{digest}.json"
    if path.is_file():
        data = json.loads(path.read_text())
    else:
        data = fit_robot(robot)
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(f".{os.getpid()}.tmp")
        partial.write_text(json.dumps(data, indent=1) + "\n")
        partial.replace(path)  # whole or not at all, when processes fit at once
    return arm_spheres.grouped([data["links"][name] for name in data["order"]])
