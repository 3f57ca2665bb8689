"""Content hashes of a robot description, for caches of what is derived from it.

A hash covers the description's values and the bytes of every file they use (URDF, SRDF and the
collision meshes of the links involved), never a path: the same robot hashes the same on every
machine, and editing a mesh invalidates what was fitted to it (arm spheres, stability weights).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

from gracelang.robots.description import Robot
from gracelang.robots.urdf import read_urdf

Part = Literal["arm", "gripper"]


@lru_cache(maxsize=256)
def _file_digest(path: Path, mtime_ns: int, size: int) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _digest(path: Path) -> str:
    stat = path.stat()
    return _file_digest(path, stat.st_mtime_ns, stat.st_size)


def _canonical(value: Any) -> Any:
    if isinstance(value, Path):
        return _digest(value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, tuple | list):
        return [_canonical(v) for v in value]
    if isinstance(value, float):
        return repr(value)
    return value


def _meshes(urdf: Path, base: str, links: set[str] | None) -> list[str]:
    """Digests of the collision meshes of `links` (None: every link below `base`)."""
    parsed = read_urdf(urdf, str(urdf))
    if links is None:
        links = {base} | {j.child for j in parsed.joints.values() if parsed.chain(base, j.child)}
    return [_digest(m) for link in sorted(links) for m in parsed.collision_meshes.get(link, ())]


def arm_links(robot: Robot) -> tuple[str, ...]:
    """The links the arm's joints move, from its base to its tip link, in chain order."""
    arm = robot.arm
    chain = read_urdf(arm.urdf, str(arm.urdf)).chain(arm.base_link, arm.tip_link) or ()
    return tuple(j.child for j in chain)


def _part(robot: Robot, part: Part) -> dict[str, Any]:
    if part == "arm":
        arm = robot.arm
        links = {arm.base_link, *arm_links(robot)}
        return {"arm": _canonical(arm), "meshes": _meshes(arm.urdf, arm.base_link, links)}
    gripper = robot.gripper
    meshes = (
        _meshes(gripper.urdf, gripper.base_link, None)
        if gripper.urdf is not None and gripper.base_link is not None
        else []
    )
    return {"gripper": _canonical(gripper), "meshes": meshes}


def file_hash(robot: Robot, part: Part | None = None) -> str:
    """sha256 (hex) of the arm's, the gripper's (`part`) or the whole description's content."""
    parts: tuple[Part, ...] = (part,) if part is not None else ("arm", "gripper")
    content = {p: _part(robot, p) for p in parts}
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()
