"""Reading scene files (TOML) into typed `Scene` objects, with errors that name file and key.

    [scene]            name, description, targets = ["mug"], floor_z
    [robot]            position = [x, y, z], yaw (rad), home = [7 joint angles],
                       [robot.homes] NAME = [joint angles] (another robot's home)
    [[fixture]]        name, type (table|shelf|container|bowl|block), position, yaw, size, ...
    [[object]]         name, kind, position, rpy or yaw, params = {...}, fixed
                       or a user's file: mesh = "x.obj" | urdf = "x.urdf", scale, mass,
                       friction, [[object.part]] (see gracelang/scenes/user_objects.py)
    [[camera]]         position, look_at, up, width, height, fov_deg, near, far, noise

See docs/scenes.md for every key.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from gracelang.errors import GraceRuntimeError
from gracelang.scenes.model import (
    CameraSpec,
    FixtureSpec,
    ObjectSpec,
    RobotSpec,
    Scene,
    pose_matrix,
)
from gracelang.scenes.objects import KINDS, object_params
from gracelang.scenes.user_objects import is_user_object, parse_user_object

FIXTURE_TYPES = ("table", "shelf", "container", "bowl", "block")
_SIZE_LENGTH = {"table": 2, "shelf": 3, "container": 3, "bowl": 2, "block": 3}
_TOP_KEYS = {"scene", "robot", "fixture", "object", "camera"}


class SceneError(GraceRuntimeError):
    """A scene is unknown or its file is malformed; names the file, the key and what was wanted."""

    def __init__(self, source: str, key: str | None, expected: str, got: Any = None):
        self.source, self.key, self.expected, self.got = source, key, expected, got
        where = f"{source}: key '{key}'" if key else source
        tail = "" if got is None else f"; got {got!r}"
        super().__init__(f"{where}: expected {expected}{tail}")


def builtin_scenes() -> tuple[str, ...]:
    """Names of the scenes shipped with gracelang."""
    files = resources.files("gracelang.scenes").joinpath("data").iterdir()
    return tuple(sorted(f.name[:-5] for f in files if f.name.endswith(".toml")))


def load_scene(name_or_path: str | Path) -> Scene:
    """A built-in scene by name (`shelf`, `diner`, `box`, `bowl`, ...), a generated one
    (`gen-shelf:7`, see `generate.py`) or a scene file by path."""
    from gracelang.scenes.generate import generate_scene, is_generated

    if is_generated(str(name_or_path)):
        return generate_scene(str(name_or_path))
    text, source = _read(str(name_or_path))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SceneError(source, None, f"valid TOML ({e})") from e
    return parse_scene(data, source)


def _read(name_or_path: str) -> tuple[str, str]:
    path = Path(name_or_path)
    if name_or_path.endswith(".toml") or path.exists() or "/" in name_or_path:
        if not path.is_file():
            raise SceneError(str(path), None, "an existing scene file")
        return path.read_text(), str(path)
    names = builtin_scenes()
    if name_or_path not in names:
        raise SceneError(
            name_or_path,
            None,
            f"a built-in scene name ({', '.join(names)}), a generated one (FAMILY:SEED with "
            "FAMILY gen-table, gen-shelf or gen-box) or a path to a .toml file",
        )
    ref = resources.files("gracelang.scenes").joinpath("data", name_or_path + ".toml")
    return ref.read_text(), f"builtin:{name_or_path}"


class _Reader:
    """Typed access to one TOML table; every failure raises SceneError with the dotted key."""

    def __init__(self, source: str, table: Any, where: str):
        if not isinstance(table, dict):
            raise SceneError(source, where, "a table", table)
        self.source, self.table, self.where = source, table, where

    def key(self, name: str) -> str:
        return f"{self.where}.{name}" if self.where else name

    def fail(self, name: str, expected: str, got: Any = None) -> SceneError:
        return SceneError(self.source, self.key(name), expected, got)

    def check_keys(self, allowed: set[str]) -> None:
        for name in self.table:
            if name not in allowed:
                raise self.fail(name, f"one of the keys {', '.join(sorted(allowed))}", name)

    def has(self, name: str) -> bool:
        return name in self.table

    def string(self, name: str, default: str | None = None) -> str:
        value = self.table.get(name, default)
        if not isinstance(value, str):
            raise self.fail(name, "a string", value)
        return value

    def number(self, name: str, default: float | None = None, positive: bool = False) -> float:
        value = self.table.get(name, default)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(name, "a number" + (" (required)" if value is None else ""), value)
        if positive and value <= 0:
            raise self.fail(name, "a positive number", value)
        return float(value)

    def vector(
        self, name: str, n: int | None, default: Any = None, positive: bool = False
    ) -> tuple[float, ...]:
        value = self.table.get(name, default)
        count = f"{n} numbers" if n else "numbers"
        ok = isinstance(value, list) and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in value
        )
        if not ok or (n is not None and len(value) != n) or not value:
            raise self.fail(
                name, f"a list of {count}" + (" (required)" if value is None else ""), value
            )
        if positive and min(value) <= 0:
            raise self.fail(name, f"a list of {count}, all positive", value)
        return tuple(float(v) for v in value)

    def vector3(self, name: str, default: Any = None) -> tuple[float, float, float]:
        x, y, z = self.vector(name, 3, default)
        return x, y, z

    def rpy(self) -> tuple[float, float, float]:
        if self.has("rpy") and self.has("yaw"):
            raise self.fail("yaw", "either 'rpy' or 'yaw', not both")
        if self.has("rpy"):
            return self.vector3("rpy")
        return (0.0, 0.0, self.number("yaw", 0.0))

    def tables(self, name: str) -> list[_Reader]:
        value = self.table.get(name, [])
        if not isinstance(value, list):
            raise self.fail(name, f"an array of tables ([[{name}]])", value)
        return [_Reader(self.source, t, f"{name}[{i}]") for i, t in enumerate(value)]


def parse_scene(data: dict[str, Any], source: str) -> Scene:
    """Validate a parsed TOML document and build the Scene."""
    top = _Reader(source, data, "")
    top.check_keys(_TOP_KEYS)
    if "scene" not in data:
        raise SceneError(source, "scene", "a [scene] table with at least 'targets'")
    head = _Reader(source, data["scene"], "scene")
    head.check_keys({"name", "description", "targets", "floor_z"})
    objects = tuple(_object(r) for r in top.tables("object"))
    names = [o.name for o in objects]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise SceneError(source, f"object[{i}].name", "a name not used by another object", name)
    targets = head.table.get("targets")
    if not isinstance(targets, list) or not targets or not all(t in names for t in targets):
        raise head.fail(
            "targets", f"a non-empty list of object names ({', '.join(names)})", targets
        )
    return Scene(
        name=head.string("name", Path(source.removeprefix("builtin:")).stem),
        source=source,
        fixtures=tuple(_fixture(r) for r in top.tables("fixture")),
        objects=objects,
        targets=tuple(targets),
        robot=_robot(_Reader(source, data.get("robot", {}), "robot")),
        cameras=tuple(_camera(r) for r in top.tables("camera")),
        floor_z=head.number("floor_z", 0.0),
        description=head.string("description", ""),
    )


def _robot(r: _Reader) -> RobotSpec:
    r.check_keys({"position", "yaw", "home", "homes"})
    T = pose_matrix(r.vector("position", 3, [0.0, 0.0, 0.0]), (0.0, 0.0, r.number("yaw", 0.0)))
    homes = _Reader(r.source, r.table.get("homes", {}), r.key("homes"))
    named = tuple((name, homes.vector(name, None)) for name in homes.table)
    if r.has("home"):
        return RobotSpec(T, r.vector("home", 7), named)
    return RobotSpec(T, homes=named)


def _fixture(r: _Reader) -> FixtureSpec:
    r.check_keys({"name", "type", "position", "yaw", "size", "thickness", "boards", "color"})
    kind = r.string("type", "")
    if kind not in FIXTURE_TYPES:
        raise r.fail("type", f"one of {', '.join(FIXTURE_TYPES)}", kind)
    T = pose_matrix(r.vector("position", 3), (0.0, 0.0, r.number("yaw", 0.0)))
    size = r.vector("size", _SIZE_LENGTH[kind], positive=True)
    boards = r.vector("boards", None) if r.has("boards") else ()
    if boards and kind != "shelf":
        raise r.fail("boards", "no 'boards' (only a shelf has boards)", list(boards))
    red, green, blue = r.vector("color", 3) if r.has("color") else (0.72, 0.6, 0.45)
    return FixtureSpec(
        r.string("name", kind),
        kind,
        T,
        size,
        r.number("thickness", 0.02, positive=True),
        boards,
        (red, green, blue),
    )


def _object(r: _Reader) -> ObjectSpec:
    if is_user_object(r.table):
        return parse_user_object(r, pose_matrix(r.vector("position", 3), r.rpy()), _fixed(r))
    r.check_keys({"name", "kind", "position", "rpy", "yaw", "params", "fixed"})
    kind = r.string("kind", "")
    if kind not in KINDS:
        raise r.fail("kind", f"one of the object kinds {', '.join(KINDS)}", kind)
    params = _Reader(r.source, r.table.get("params", {}), r.key("params"))
    allowed = object_params(kind)
    params.check_keys(set(allowed))
    values = {k: params.number(k, positive=True) for k in params.table}
    T = pose_matrix(r.vector("position", 3), r.rpy())
    return ObjectSpec(r.string("name", kind), kind, T, values, _fixed(r))


def _fixed(r: _Reader) -> bool:
    fixed = r.table.get("fixed", False)
    if not isinstance(fixed, bool):
        raise r.fail("fixed", "true or false", fixed)
    return fixed


def _camera(r: _Reader) -> CameraSpec:
    r.check_keys(
        {"position", "look_at", "up", "width", "height", "fov_deg", "near", "far", "noise"}
    )
    d = CameraSpec((0, 0, 0), (1, 0, 0))
    return CameraSpec(
        position=r.vector3("position"),
        look_at=r.vector3("look_at"),
        up=r.vector3("up", list(d.up)),
        width=int(r.number("width", d.width, positive=True)),
        height=int(r.number("height", d.height, positive=True)),
        fov_deg=r.number("fov_deg", d.fov_deg, positive=True),
        near=r.number("near", d.near, positive=True),
        far=r.number("far", d.far, positive=True),
        noise=r.number("noise", d.noise),
    )
