"""Robot descriptions as data: an arm from a URDF and a parallel-jaw gripper (docs/own-robot.md).

`resolve_robot` turns a name of a shipped description (`gracec robots` lists them) or a TOML
file into a checked, frozen `Robot`; `file_hash` keys the caches of what is derived from one.
This stage imports nothing of gracelang's but its errors, and no numerical library, so the
numbers of a gripper are available to the language's schemas at no cost.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from gracelang.robots import shipped
from gracelang.robots.description import (
    Arm,
    ArmJoint,
    Box,
    Finger,
    FingerJoint,
    Gripper,
    Pad,
    Robot,
    Transform,
)
from gracelang.robots.errors import RobotError
from gracelang.robots.hashing import arm_links, file_hash
from gracelang.robots.load import load_robot

__all__ = [
    "DEFAULT_ROBOT",
    "Arm",
    "ArmJoint",
    "Box",
    "Finger",
    "FingerJoint",
    "Gripper",
    "Pad",
    "Robot",
    "RobotError",
    "Transform",
    "arm_links",
    "file_hash",
    "load_robot",
    "resolve_robot",
    "robot_key",
    "shipped_names",
]

DEFAULT_ROBOT = "panda"


@lru_cache(maxsize=32)
def _load_cached(path: Path, mtime_ns: int, size: int) -> Robot:
    return load_robot(path)


def _load(path: Path) -> Robot:
    stat = path.stat()
    return _load_cached(path, stat.st_mtime_ns, stat.st_size)


def shipped_names() -> list[str]:
    """The names of the shipped robot descriptions."""
    return shipped.names()


def resolve_robot(robot: str | Path | Robot = DEFAULT_ROBOT) -> Robot:
    """A `Robot` from a shipped name (`panda`), a description file's path, or a `Robot`.

    A string is a path when such a file exists or it ends in `.toml`, else a shipped name.
    Loaded once per file version; RobotError (exit 2 in `gracec`) names what is wrong.
    """
    if isinstance(robot, Robot):
        return robot
    path = Path(robot).expanduser()
    if isinstance(robot, Path) or path.is_file() or str(robot).endswith(shipped.SUFFIX):
        if not path.is_file():
            raise RobotError(f"{path}: no such robot description")
        return _load(path.resolve())
    try:
        return _load(shipped.path_of(str(robot)))
    except KeyError:
        names = ", ".join(shipped.names())
        raise RobotError(
            f"unknown robot {robot!r}: the shipped ones are {names} (gracec robots); "
            "or give the path of a description file (docs/own-robot.md)"
        ) from None


def robot_key(robot: str | Path | Robot) -> str:
    """How a context names its robot: the shipped name for a shipped description, else the
    description file's path. Checks the description on the way (RobotError if it is bad)."""
    source = resolve_robot(robot).source
    for name in shipped.names():
        if shipped.path_of(name) == source:
            return name
    return str(source)
