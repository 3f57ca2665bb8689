"""Writing a Scene back to TOML (used to store settled poses in the built-in scene files)."""

from __future__ import annotations

import json

import numpy as np

from gracelang.scenes.model import CameraSpec, FixtureSpec, ObjectSpec, Scene, matrix_rpy


def _num(x: float) -> str:
    return f"{float(x):.6g}"


def _vec(values) -> str:
    return "[" + ", ".join(_num(v) for v in values) + "]"


def _yaw(T: np.ndarray) -> float:
    return float(np.arctan2(T[1, 0], T[0, 0]))


def _fixture(f: FixtureSpec) -> list[str]:
    lines = [
        "[[fixture]]",
        f'name = "{f.name}"',
        f'type = "{f.type}"',
        f"position = {_vec(f.T_world_fixture[:3, 3])}",
        f"yaw = {_num(_yaw(f.T_world_fixture))}",
        f"size = {_vec(f.size)}",
        f"thickness = {_num(f.thickness)}",
        f"color = {_vec(f.color)}",
    ]
    if f.boards:
        lines.append(f"boards = {_vec(f.boards)}")
    return lines


def _object(o: ObjectSpec) -> list[str]:
    lines = [
        "[[object]]",
        f'name = "{o.name}"',
        f'kind = "{o.kind}"',
        f"position = {_vec(o.T_world_object[:3, 3])}",
        f"rpy = {_vec(matrix_rpy(o.T_world_object))}",
    ]
    if o.source is not None:
        return lines + _user_object(o)
    if o.params:
        inner = ", ".join(f"{k} = {_num(v)}" for k, v in o.params.items())
        lines.append(f"params = {{ {inner} }}")
    if o.fixed:
        lines.append("fixed = true")
    return lines


def _user_object(o: ObjectSpec) -> list[str]:
    """The keys of a mesh or URDF object; file paths are written absolute."""
    source = o.source
    assert source is not None
    lines = [f"{'urdf' if source.urdf else 'mesh'} = {json.dumps(source.path)}"]
    lines.append(f"scale = {_num(source.scale)}")
    if source.rest != "body":
        lines.append(f'rest = "{source.rest}"')
    if o.mass is not None:
        lines.append(f"mass = {_num(o.mass)}")
    if o.friction is not None:
        lines.append(f"friction = {_num(o.friction)}")
    if o.fixed:
        lines.append("fixed = true")
    for part in source.parts:
        lines += ["[[object.part]]", f'name = "{part.name}"']
        lines.append(
            f"mesh = {json.dumps(part.mesh)}"
            if part.shape == "mesh"
            else f"{part.shape} = {_vec(part.values)}"
        )
    return lines


def _camera(c: CameraSpec) -> list[str]:
    return [
        "[[camera]]",
        f"position = {_vec(c.position)}",
        f"look_at = {_vec(c.look_at)}",
        f"up = {_vec(c.up)}",
        f"width = {c.width}",
        f"height = {c.height}",
        f"fov_deg = {_num(c.fov_deg)}",
        f"noise = {_num(c.noise)}",
    ]


def scene_to_toml(scene: Scene, header: str = "") -> str:
    """The TOML text of a scene; `load_scene` of it gives back an equal scene."""
    lines = [f"# {line}" for line in header.splitlines()]
    lines += [
        "[scene]",
        f'name = "{scene.name}"',
        f"description = {json.dumps(scene.description)}",
        "targets = [" + ", ".join(f'"{t}"' for t in scene.targets) + "]",
        f"floor_z = {_num(scene.floor_z)}",
        "",
        "[robot]",
        f"position = {_vec(scene.robot.T_world_base[:3, 3])}",
        f"yaw = {_num(_yaw(scene.robot.T_world_base))}",
        f"home = {_vec(scene.robot.home)}",
    ]
    if scene.robot.homes:
        lines += ["", "[robot.homes]"]
        lines += [f"{name} = {_vec(q)}" for name, q in scene.robot.homes]
    for block in (
        [_fixture(f) for f in scene.fixtures]
        + [_object(o) for o in scene.objects]
        + [_camera(c) for c in scene.cameras]
    ):
        lines += ["", *block]
    return "\n".join(lines) + "\n"
