"""Reading a robot description file (TOML; docs/own-robot.md is its reference).

Every key is checked: unknown keys, missing keys, values of the wrong kind or sign, and the
URDF facts the description relies on (its links, the chain from base to tip, the finger joints,
the collision mesh files). Each problem is a RobotError that names the file and the key.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from pathlib import Path
from typing import Any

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
    Vector,
    apply,
    rotation_rpy,
    transform,
)
from gracelang.robots.errors import RobotError
from gracelang.robots.packages import resolve_file
from gracelang.robots.urdf import MOVABLE, Urdf, read_urdf

_TOP = {"name", "summary", "arm", "gripper"}
_ARM = {"urdf", "srdf", "base_link", "tip_link", "ready", "mount", "wrist"}
_GRIPPER = {
    "urdf",
    "base_link",
    "grasp_frame",
    "tcp_depth",
    "fingertip_depth",
    "max_opening",
    "pregrasp_distance",
    "collision_padding",
    "closing_force",
    "finger",
    "pad",
    "palm",
    "joints",
    "opening_curve",
}
_OPTIONAL_GRIPPER = {"urdf", "base_link", "grasp_frame", "opening_curve"}
_TRANSFORM = {"xyz", "rpy", "rotation"}
_BOX = {"center", "half_extents"}
_FINGER = {"mount_depth", "length", "thickness", "width"}
_OPTIONAL_FINGER = {"tip_thickness"}
_PAD = {"length", "width"}
_JOINT = {"name", "open", "closed", "mimic", "multiplier", "offset"}
_MESH_SUFFIXES = {".stl", ".obj", ".dae", ".ply", ".off", ".glb", ".gltf"}


class _Table:
    """One TOML table with the file and the dotted key for messages."""

    def __init__(self, data: Any, file: Path, key: str, known: set[str], required: set[str]):
        self.file, self.key = file, key
        if not isinstance(data, dict):
            raise self.error("", f"must be a table, got {type(data).__name__}")
        self.data = data
        for name in data:
            if name not in known:
                close = difflib.get_close_matches(name, sorted(known), n=1)
                hint = f"; did you mean {close[0]!r}?" if close else ""
                raise self.error(name, f"unknown key (known: {', '.join(sorted(known))}){hint}")
        for name in sorted(required - set(data)):
            raise self.error(name, "missing")

    def where(self, name: str) -> str:
        dotted = f"{self.key}.{name}" if self.key and name else self.key or name
        return f"{self.file}: {dotted}" if dotted else str(self.file)

    def error(self, name: str, message: str) -> RobotError:
        return RobotError(f"{self.where(name)}: {message}")

    def has(self, name: str) -> bool:
        return name in self.data

    def string(self, name: str, default: str | None = None) -> str:
        value = self.data.get(name, default)
        if not isinstance(value, str) or not value:
            raise self.error(name, f"must be a non-empty string, got {value!r}")
        return value

    def number(self, name: str, *, positive: bool = False, nonnegative: bool = False) -> float:
        value = self.data.get(name)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(name, f"must be a number, got {value!r}")
        number = float(value)
        if not math.isfinite(number):
            raise self.error(name, f"must be finite, got {value!r}")
        if positive and number <= 0:
            raise self.error(name, f"must be > 0, got {value!r}")
        if nonnegative and number < 0:
            raise self.error(name, f"must be ≥ 0, got {value!r}")
        return number

    def numbers(self, name: str, length: int | None = None) -> tuple[float, ...]:
        value = self.data.get(name)
        ok = isinstance(value, list) and all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in value
        )
        if not isinstance(value, list) or not ok or (length is not None and len(value) != length):
            count = f"{length} " if length is not None else ""
            raise self.error(name, f"must be a list of {count}finite numbers, got {value!r}")
        return tuple(float(v) for v in value)

    def vector(self, name: str) -> Vector:
        x, y, z = self.numbers(name, 3)
        return (x, y, z)

    def table(self, name: str, known: set[str], required: set[str]) -> _Table:
        return _Table(
            self.data[name], self.file, self.where(name).split(": ", 1)[1], known, required
        )


def _transform(table: _Table, name: str) -> Transform:
    """`{xyz = [..], rpy = [..]}` or `{xyz = [..], rotation = [[..], [..], [..]]}` (rows)."""
    t = table.table(name, _TRANSFORM, set())
    if t.has("rpy") and t.has("rotation"):
        raise t.error("rotation", "give either rpy or rotation, not both")
    xyz = t.vector("xyz") if t.has("xyz") else (0.0, 0.0, 0.0)
    if t.has("rotation"):
        rows = t.data["rotation"]
        if not isinstance(rows, list) or len(rows) != 3:
            raise t.error("rotation", "must be 3 rows of 3 numbers")
        sub = _Table(
            {str(i): row for i, row in enumerate(rows)}, t.file, t.key, {"0", "1", "2"}, set()
        )
        r = tuple(sub.vector(str(i)) for i in range(3))
        rotation = (r[0], r[1], r[2])
        for i in range(3):
            for j in range(3):
                dot = sum(rotation[i][k] * rotation[j][k] for k in range(3))
                if abs(dot - (i == j)) > 1e-6:
                    raise t.error("rotation", "is not orthonormal")
        det = (
            rotation[0][0] * (rotation[1][1] * rotation[2][2] - rotation[1][2] * rotation[2][1])
            - rotation[0][1] * (rotation[1][0] * rotation[2][2] - rotation[1][2] * rotation[2][0])
            + rotation[0][2] * (rotation[1][0] * rotation[2][1] - rotation[1][1] * rotation[2][0])
        )
        if det < 0:
            raise t.error("rotation", "is a reflection (determinant -1)")
    elif t.has("rpy"):
        rotation = rotation_rpy(*t.vector("rpy"))
    else:
        rotation = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    return transform(rotation, xyz)


def _box(table: _Table, name: str) -> Box:
    t = table.table(name, _BOX, _BOX)
    half = t.vector("half_extents")
    if min(half) <= 0:
        raise t.error("half_extents", f"must be > 0, got {list(half)}")
    return Box(t.vector("center"), half)


def _check_meshes(urdf: Urdf, links: set[str], where: str) -> None:
    for link in sorted(links):
        for mesh in urdf.collision_meshes.get(link, ()):
            if not mesh.is_file():
                raise RobotError(f"{where}: link {link!r}: collision mesh missing: {mesh}")
            if mesh.suffix.lower() not in _MESH_SUFFIXES:
                raise RobotError(f"{where}: link {link!r}: unknown mesh format: {mesh}")


def _arm(table: _Table, folder: Path) -> tuple[Arm, Urdf]:
    t = table.table("arm", _ARM, {"urdf", "base_link", "tip_link", "ready"})
    urdf_path = resolve_file(t.string("urdf"), folder, t.where("urdf"))
    urdf = read_urdf(urdf_path, t.where("urdf"))
    srdf = resolve_file(t.string("srdf"), folder, t.where("srdf")) if t.has("srdf") else None
    base, tip = t.string("base_link"), t.string("tip_link")
    for key, link in (("base_link", base), ("tip_link", tip)):
        if link not in urdf.links:
            close = difflib.get_close_matches(link, sorted(urdf.links), n=3)
            raise t.error(key, f"no link {link!r} in {urdf_path} (close: {close})")
    chain = urdf.chain(base, tip)
    if chain is None:
        raise t.error("tip_link", f"{tip!r} is not on a chain below {base!r} in {urdf_path}")
    joints = tuple(
        ArmJoint(j.name, j.type, j.lower, j.upper, j.velocity, j.effort)
        for j in chain
        if j.type in MOVABLE and j.mimic is None
    )
    if len(joints) not in (6, 7):
        raise t.error(
            "tip_link",
            f"the chain {base} → {tip} has {len(joints)} movable joints; 6 or 7 are supported",
        )
    ready = t.numbers("ready", len(joints))
    for joint, value in zip(joints, ready, strict=True):
        if not joint.lower - 1e-9 <= value <= joint.upper + 1e-9:
            raise t.error(
                "ready", f"{joint.name} = {value} is outside [{joint.lower}, {joint.upper}]"
            )
    _check_meshes(urdf, {base, *(j.child for j in chain)}, t.where("urdf"))
    mount = (
        _transform(t, "mount")
        if t.has("mount")
        else transform(((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), (0.0, 0.0, 0.0))
    )
    first = next(i for i, j in enumerate(chain) if j.type in MOVABLE)
    reach = sum(math.dist((0.0, 0.0, 0.0), j.xyz) for j in chain[first + 1 :])
    reach += math.dist((0.0, 0.0, 0.0), (mount[0][3], mount[1][3], mount[2][3]))
    wrist = _box(t, "wrist") if t.has("wrist") else None
    arm = Arm(urdf_path, srdf, base, tip, joints, ready, mount, wrist, reach)
    return arm, urdf


def _finger_joints(t: _Table, urdf: Urdf | None) -> tuple[FingerJoint, ...]:
    rows = t.data["joints"]
    if not isinstance(rows, list) or not rows:
        raise t.error("joints", "must be a list of tables ([[gripper.joints]])")
    joints: list[FingerJoint] = []
    for i, row in enumerate(rows):
        j = _Table(row, t.file, f"{t.key}.joints[{i}]", _JOINT, {"name"})
        name = j.string("name")
        if j.has("mimic"):
            if j.has("open") or j.has("closed"):
                raise j.error("mimic", "a mimic joint follows its leader: give no open or closed")
            leader = next((k for k in joints if k.name == j.string("mimic")), None)
            if leader is None or leader.mimic is not None:
                raise j.error(
                    "mimic", f"{j.string('mimic')!r} is not an actuated joint listed above"
                )
            mult = j.number("multiplier") if j.has("multiplier") else 1.0
            off = j.number("offset") if j.has("offset") else 0.0
            joints.append(
                FingerJoint(
                    name,
                    mult * leader.open + off,
                    mult * leader.closed + off,
                    leader.name,
                    mult,
                    off,
                )
            )
        else:
            if i > 0:
                raise j.error("mimic", "only the first joint is actuated; the others must mimic it")
            for key in ("open", "closed"):
                if not j.has(key):
                    raise j.error(key, "missing")
            if j.has("multiplier") or j.has("offset"):
                raise j.error("multiplier", "only a mimic joint has a multiplier and an offset")
            if j.number("open") == j.number("closed"):
                raise j.error("open", "must differ from closed")
            joints.append(FingerJoint(name, j.number("open"), j.number("closed")))
        if urdf is not None:
            joint = urdf.joints.get(name)
            if joint is None or joint.type not in MOVABLE:
                raise j.error("name", f"no movable joint {name!r} in {urdf.path}")
            made = joints[-1]
            if joint.mimic is not None and (joint.mimic, joint.multiplier, joint.offset) != (
                made.mimic,
                made.multiplier,
                made.offset,
            ):
                raise j.error(
                    "mimic",
                    f"the URDF has {name} = {joint.multiplier} · {joint.mimic} + {joint.offset}",
                )
            for key, value in (("open", made.open), ("closed", made.closed)):
                if not joint.lower - 1e-6 <= value <= joint.upper + 1e-6:
                    raise j.error(
                        key, f"{value} is outside the URDF's limits [{joint.lower}, {joint.upper}]"
                    )
    return tuple(joints)


def _opening_curve(
    t: _Table, actuated: FingerJoint, max_opening: float, tcp_depth: float
) -> tuple[tuple[tuple[float, float], ...], tuple[tuple[float, float], ...]]:
    """(opening, joint value) and (opening, TCP depth) pairs from `opening_curve`, whose rows
    are [opening, q] or, for pads that move along +z as the fingers close, [opening, q, depth]."""
    if not t.has("opening_curve"):
        ends = (0.0, max_opening)
        return ((0.0, actuated.closed), (max_opening, actuated.open)), tuple(
            (o, tcp_depth) for o in ends
        )
    rows = t.data["opening_curve"]
    if not isinstance(rows, list) or len(rows) < 2:
        raise t.error("opening_curve", "must be ≥ 2 rows [opening, joint value(, tcp depth)]")
    sub = _Table(
        {str(i): r for i, r in enumerate(rows)},
        t.file,
        f"{t.key}.opening_curve",
        {str(i) for i in range(len(rows))},
        set(),
    )
    width = len(rows[0]) if isinstance(rows[0], list) and len(rows[0]) in (2, 3) else 2
    curve = tuple(sub.numbers(str(i), width) for i in range(len(rows)))
    openings = [c[0] for c in curve]
    if openings != sorted(set(openings)) or openings[0] < 0.0 or openings[-1] != max_opening:
        raise t.error(
            "opening_curve",
            f"openings must rise strictly from ≥ 0 to max_opening ({max_opening}), got {openings}",
        )
    depths = [c[2] if width == 3 else tcp_depth for c in curve]
    if depths[-1] != tcp_depth or min(depths) <= 0:
        raise t.error(
            "opening_curve",
            f"tcp depths must be > 0 and end at tcp_depth ({tcp_depth}) fully open, got {depths}",
        )
    return (
        tuple((c[0], c[1]) for c in curve),
        tuple((o, d) for o, d in zip(openings, depths, strict=True)),
    )


def _gripper(table: _Table, folder: Path, arm: Arm, arm_urdf: Urdf) -> Gripper:
    t = table.table("gripper", _GRIPPER, _GRIPPER - _OPTIONAL_GRIPPER)
    urdf: Urdf | None = None
    path: Path | None = None
    if t.has("urdf"):
        path = resolve_file(t.string("urdf"), folder, t.where("urdf"))
        urdf = arm_urdf if path == arm.urdf else read_urdf(path, t.where("urdf"))
    base = t.string("base_link") if t.has("base_link") else None
    if urdf is not None:
        if base is None:
            raise t.error("base_link", "missing (the gripper has a urdf)")
        if base not in urdf.links:
            raise t.error("base_link", f"no link {base!r} in {urdf.path}")
        below = {j.child for j in urdf.joints.values() if urdf.chain(base, j.child)}
        _check_meshes(urdf, {base, *below}, t.where("urdf"))
    identity = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    grasp = (
        _transform(t, "grasp_frame")
        if t.has("grasp_frame")
        else transform(identity, (0.0, 0.0, 0.0))
    )
    f = t.table("finger", _FINGER | _OPTIONAL_FINGER, _FINGER)
    sizes = {k: f.number(k, positive=True) for k in ("mount_depth", "length", "thickness", "width")}
    tip = f.number("tip_thickness", positive=True) if f.has("tip_thickness") else None
    finger = Finger(**sizes, tip_thickness=tip)
    if finger.tip_thickness is not None and finger.tip_thickness > finger.thickness:
        thicker = f"{finger.tip_thickness} is thicker than the finger ({finger.thickness})"
        raise f.error("tip_thickness", thicker)
    p = t.table("pad", _PAD, _PAD)
    pad = Pad(p.number("length", positive=True), p.number("width", positive=True))
    if pad.length > finger.length:
        raise p.error("length", f"{pad.length} is longer than the finger ({finger.length})")
    max_opening = t.number("max_opening", positive=True)
    tcp = t.number("tcp_depth", positive=True)
    joints = _finger_joints(t, urdf)
    opening_curve, tcp_curve = _opening_curve(t, joints[0], max_opening, tcp)
    gripper = Gripper(
        urdf=path,
        base_link=base,
        T_base_grasp=grasp,
        tcp_depth=tcp,
        fingertip_depth=t.number("fingertip_depth", positive=True),
        max_opening=max_opening,
        pregrasp_distance=t.number("pregrasp_distance", nonnegative=True),
        collision_padding=t.number("collision_padding", nonnegative=True),
        closing_force=t.number("closing_force", positive=True),
        finger=finger,
        pad=pad,
        palm=_box(t, "palm"),
        joints=joints,
        opening_curve=opening_curve,
        tcp_curve=tcp_curve,
    )
    tcp_in_flange = apply(arm.T_flange_gripper, apply(grasp, (0.0, 0.0, tcp)))
    if tcp_in_flange[2] <= 0:
        raise table.error(
            "arm.mount",
            f"puts the TCP behind the flange (z = {tcp_in_flange[2]:.4f} m in the frame of "
            f"{arm.tip_link})",
        )
    return gripper


def load_robot(path: str | Path) -> Robot:
    """Read and check the description at `path`; RobotError naming the file and key if bad."""
    file = Path(path).expanduser().resolve()
    if not file.is_file():
        raise RobotError(f"{file}: no such robot description")
    try:
        data = tomllib.loads(file.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise RobotError(f"{file}: not valid TOML: {e}") from None
    top = _Table(data, file, "", _TOP, {"name", "arm", "gripper"})
    arm, arm_urdf = _arm(top, file.parent)
    gripper = _gripper(top, file.parent, arm, arm_urdf)
    summary = top.string("summary") if top.has("summary") else ""
    return Robot(top.string("name"), summary, file, arm, gripper)
