"""The arm spheres of any robot description: the shipped ones for the Panda's arm and for the
other shipped robots' arms (`FITTED`, by the arm's content hash), else spheres fitted to the
chain's collision meshes on first use and kept on disk by that hash.

    python -m gracelang.criteria.collision.robot_spheres NAME...

fits the named robots' arms and writes them to `FITTED` (run it when a shipped robot's model
files change: their hash changes, and until then the spheres are fitted on first use)."""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path

from gracelang.cache import cache_root, write_atomic
from gracelang.criteria.collision import arm_spheres
from gracelang.criteria.collision.arm_spheres import ArmSpheres
from gracelang.criteria.collision.fit_arm_spheres import fit_robot
from gracelang.robots import Robot, file_hash, resolve_robot

FITTED = Path(__file__).with_name("fitted_spheres")  # {arm hash}.json of the shipped robots


def cache_dir() -> Path:
    """Where spheres fitted to a robot's meshes are kept: `arm_spheres` in the user cache
    (gracelang.cache)."""
    return cache_root() / "arm_spheres"


@functools.lru_cache(maxsize=8)
def for_robot(robot: Robot) -> ArmSpheres:
    """The arm spheres of a robot description: the shipped ones (the Panda's, or `FITTED` under
    the arm's `file_hash`), else spheres fitted to the chain's collision meshes
    (`fit_arm_spheres.fit_robot`, about 20 s), kept in `cache_dir()` under that hash so that
    they are fitted once."""
    digest = file_hash(robot, "arm")
    if digest == file_hash(resolve_robot("panda"), "arm"):
        return arm_spheres.load()
    shipped, path = FITTED / f"{digest}.json", cache_dir() / f"{digest}.json"
    if shipped.is_file():
        data = json.loads(shipped.read_text())
    elif path.is_file():
        data = json.loads(path.read_text())
    else:
        data = fit_robot(robot)
        _write(path, data)
    return arm_spheres.grouped([data["links"][name] for name in data["order"]])


def _write(path: Path, data: dict) -> None:
    """JSON at `path`, whole or not at all when processes write it at once."""
    write_atomic(path, (json.dumps(data, indent=1) + "\n").encode())


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Fit shipped robots' arm spheres into FITTED.")
    parser.add_argument("robots", nargs="+", metavar="NAME", help="shipped robot names")
    for name in parser.parse_args(argv).robots:
        robot = resolve_robot(name)
        path = FITTED / f"{file_hash(robot, 'arm')}.json"
        _write(path, fit_robot(robot))
        print(f"{name} -> {path}")


if __name__ == "__main__":
    main()
