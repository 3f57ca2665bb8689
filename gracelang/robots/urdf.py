"""A light reading of URDF files with the standard library: links, joints, chains, mesh files.

Enough to check a robot description (its links exist, its tip is on the chain, its meshes are
there) and to list an arm's joints and limits without Pinocchio; the kinematics proper are
Pinocchio's. Namespaced attributes of other tools (`drake:acceleration`) are read without
their namespace declaration, as URDF parsers do.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from gracelang.robots.errors import RobotError
from gracelang.robots.packages import package_folder

_PREFIXED = re.compile(r"(<\/?|\s)([A-Za-z_][\w.-]*):([A-Za-z_][\w.-]*)")
MOVABLE = ("revolute", "continuous", "prismatic")


def read_text(path: Path) -> str:
    """A URDF's text with namespaced names (`drake:acceleration`, often without the namespace's
    declaration, which ElementTree refuses) flattened to `drake_acceleration`."""
    text = path.read_text(encoding="utf-8", errors="replace")
    return _PREFIXED.sub(lambda m: f"{m[1]}{m[2]}_{m[3]}" if m[2] != "xmlns" else m[0], text)


@dataclass(frozen=True)
class UrdfJoint:
    """One `<joint>`: its kind, the links it joins, its origin, axis, limits and mimic."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    velocity: float
    effort: float
    mimic: str | None
    multiplier: float
    offset: float


@dataclass(frozen=True)
class Urdf:
    """A parsed URDF: link names, joints by name, and each link's collision mesh files."""

    path: Path
    name: str
    links: frozenset[str]
    joints: dict[str, UrdfJoint]
    collision_meshes: dict[str, tuple[Path, ...]]

    def parent_joint(self, link: str) -> UrdfJoint | None:
        """The joint whose child is `link`; None at the root."""
        for joint in self.joints.values():
            if joint.child == link:
                return joint
        return None

    def chain(self, base: str, tip: str) -> tuple[UrdfJoint, ...] | None:
        """The joints from `base` to `tip` in order, or None when `tip` does not hang below it."""
        joints: list[UrdfJoint] = []
        link = tip
        while link != base:
            joint = self.parent_joint(link)
            if joint is None:
                return None
            joints.append(joint)
            link = joint.parent
        return tuple(reversed(joints))


def _floats(text: str | None, default: tuple[float, ...], where: str) -> tuple[float, ...]:
    if text is None:
        return default
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        raise RobotError(f"{where}: not numbers: {text!r}") from None
    if len(values) != len(default):
        raise RobotError(f"{where}: {len(default)} numbers expected, got {text!r}")
    return values


def _mesh_path(filename: str, urdf: Path) -> Path:
    """A `<mesh filename>`: `package://NAME/...`, `file://...`, or relative to the URDF."""
    if filename.startswith("package://"):
        name, _, rest = filename[len("package://") :].partition("/")
        return package_folder(name, f"{urdf}: mesh {filename}") / rest
    if filename.startswith("file://"):
        return Path(filename[len("file://") :])
    return (urdf.parent / filename).resolve()


def _joint(element: ET.Element, where: str) -> UrdfJoint:
    name = element.get("name", "")
    here = f"{where}: joint {name!r}"
    origin, axis = element.find("origin"), element.find("axis")
    limit, mimic = element.find("limit"), element.find("mimic")
    parent, child = element.find("parent"), element.find("child")
    if parent is None or child is None:
        raise RobotError(f"{here} has no parent or child link")
    kind = element.get("type", "")
    limits = {
        key: float(limit.get(key, default)) if limit is not None else default
        for key, default in (
            ("lower", -math.inf if kind == "continuous" else 0.0),
            ("upper", math.inf if kind == "continuous" else 0.0),
            ("velocity", math.inf),
            ("effort", math.inf),
        )
    }
    xyz = _floats(origin.get("xyz") if origin is not None else None, (0.0, 0.0, 0.0), here)
    rpy = _floats(origin.get("rpy") if origin is not None else None, (0.0, 0.0, 0.0), here)
    direction = _floats(axis.get("xyz") if axis is not None else None, (1.0, 0.0, 0.0), here)
    return UrdfJoint(
        name=name,
        type=kind,
        parent=parent.get("link", ""),
        child=child.get("link", ""),
        xyz=(xyz[0], xyz[1], xyz[2]),
        rpy=(rpy[0], rpy[1], rpy[2]),
        axis=(direction[0], direction[1], direction[2]),
        lower=limits["lower"],
        upper=limits["upper"],
        velocity=limits["velocity"],
        effort=limits["effort"],
        mimic=mimic.get("joint") if mimic is not None else None,
        multiplier=float(mimic.get("multiplier", 1.0)) if mimic is not None else 1.0,
        offset=float(mimic.get("offset", 0.0)) if mimic is not None else 0.0,
    )


def read_urdf(path: Path, where: str) -> Urdf:
    """Parse `path`; RobotError naming `where` (the description's file and key) if it cannot."""
    if not path.is_file():
        raise RobotError(f"{where}: no such file: {path}")
    text = read_text(path)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise RobotError(f"{where}: {path} is not valid XML: {e}") from None
    if root.tag != "robot":
        raise RobotError(f"{where}: {path} is not a URDF (its root element is <{root.tag}>)")
    meshes: dict[str, tuple[Path, ...]] = {}
    for link in root.findall("link"):
        files = [
            _mesh_path(mesh.get("filename", ""), path)
            for mesh in link.findall("collision/geometry/mesh")
        ]
        meshes[link.get("name", "")] = tuple(files)
    joints = {j.name: j for j in (_joint(e, str(path)) for e in root.findall("joint"))}
    return Urdf(path, root.get("name", ""), frozenset(meshes), joints, meshes)


def package_dirs(path: Path) -> list[Path]:
    """The folders Pinocchio's `package_dirs` needs for `path`: the URDF's own folder and the
    parent of each package its `package://NAME/...` mesh references name."""
    text = path.read_text(encoding="utf-8", errors="replace")
    names = sorted(set(re.findall(r"package://([^/\"']+)/", text)))
    return [path.parent, *(package_folder(n, str(path)).parent for n in names)]
