"""The `[[object]]` tables that name a user's mesh or URDF file instead of a library kind.

[[object]]
name = "my_mug"
mesh = "meshes/my_mug.obj"      # or urdf = "thing.urdf"; relative to the scene file
kind = "mug"                    # optional: the task table's row (default "mesh")
scale = 0.001                   # optional: file units to metres (default 1)
mass = 0.3                      # optional [kg]; default from the volume
friction = 0.8                  # optional lateral friction
position = [0.5, 0, 0]
yaw = 0.3
rest = "body"                   # optional: part name of surface outside every region
[[object.part]]                 # optional, any number: named regions in the object frame
name = "handle"
box = [0.03, -0.01, 0.02, 0.07, 0.01, 0.08]   # xmin, ymin, zmin, xmax, ymax, zmax [m]
[[object.part]]
name = "rim"
sphere = [0, 0, 0.1, 0.02]      # x, y, z, radius [m]
# or per-part files: [[object.part]] name = "handle"  mesh = "mug_handle.obj"
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from gracelang.scenes.meshes import MESH_FORMATS, MeshFileError, read_mesh
from gracelang.scenes.model import MeshSource, ObjectSpec, PartRegion

USER_OBJECT_KEYS = {
    "name",
    "mesh",
    "urdf",
    "kind",
    "scale",
    "mass",
    "friction",
    "position",
    "rpy",
    "yaw",
    "fixed",
    "part",
    "rest",
}


def is_user_object(table: dict[str, Any]) -> bool:
    return isinstance(table, dict) and ("mesh" in table or "urdf" in table)


def parse_user_object(r: Any, T_world_object: Any, fixed: bool) -> ObjectSpec:
    """An ObjectSpec from a `_Reader` over a mesh or URDF object table (files checked here)."""
    r.check_keys(USER_OBJECT_KEYS)
    if r.has("mesh") and r.has("urdf"):
        raise r.fail("urdf", "either 'mesh' or 'urdf', not both")
    urdf = r.has("urdf")
    path = _file(r, "urdf" if urdf else "mesh", (".urdf",) if urdf else MESH_FORMATS)
    scale = r.number("scale", 1.0, positive=True)
    parts = tuple(_part(p, scale) for p in r.tables("part"))
    names = [p.name for p in parts]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise r.fail(f"part[{i}].name", "a part name not used by another part", name)
    source = MeshSource(path, scale, parts, r.string("rest", "body"), urdf)
    if urdf:
        _check_urdf(r, path)
    else:
        for file in [path] + [p.mesh for p in parts if p.mesh]:
            read_mesh(file, scale)  # raises MeshFileError naming the file and the fix
    mass = r.number("mass", positive=True) if r.has("mass") else None
    friction = r.number("friction", positive=True) if r.has("friction") else None
    stem = Path(path).stem
    return ObjectSpec(
        r.string("name", stem),
        r.string("kind", "mesh"),
        T_world_object,
        {},
        fixed,
        source,
        mass,
        friction,
    )


def _file(r: Any, key: str, suffixes: tuple[str, ...]) -> str:
    name = r.string(key)
    base = Path(r.source).parent if not r.source.startswith("builtin:") else Path.cwd()
    path = (base / name).resolve()
    if path.suffix.lower() not in suffixes:
        raise r.fail(key, f"a file ending in {', '.join(suffixes)}", name)
    if not path.is_file():
        raise r.fail(key, f"an existing file (relative to the scene file: {path})", name)
    return str(path)


def _part(p: Any, scale: float) -> PartRegion:
    p.check_keys({"name", "box", "sphere", "mesh"})
    name = p.string("name")
    given = [k for k in ("box", "sphere", "mesh") if p.has(k)]
    if len(given) != 1:
        raise p.fail("box", "exactly one of 'box', 'sphere' or 'mesh'", given or None)
    if given[0] == "mesh":
        return PartRegion(name, "mesh", (), _file(p, "mesh", MESH_FORMATS))
    if given[0] == "box":
        v = p.vector("box", 6)
        if any(v[i] >= v[i + 3] for i in range(3)):
            raise p.fail("box", "xmin, ymin, zmin, xmax, ymax, zmax with each min < max", list(v))
        return PartRegion(name, "box", v)
    v = p.vector("sphere", 4)
    if v[3] <= 0:
        raise p.fail("sphere", "x, y, z, radius with a positive radius", list(v))
    return PartRegion(name, "sphere", v)


def urdf_links(path: str) -> list[str]:
    """The link names of a URDF file (its parts), in file order."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise MeshFileError(path, f"is not valid XML ({e})", "fix the URDF") from e
    return [link.get("name", "") for link in root.iter("link")]


def _check_urdf(r: Any, path: str) -> None:
    links = urdf_links(path)
    if not links:
        raise MeshFileError(path, "has no <link>", "give the URDF at least one link")
    if r.has("part") and any(p.has("mesh") for p in r.tables("part")):
        raise r.fail("part", "box or sphere regions for a URDF (its links are its parts)")
