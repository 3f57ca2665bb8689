"""Mesh shapes that are not the procedural library's, generated with trimesh from a seed.

Tests, benchmarks and the docs' examples write these to files and use them as a user's own mesh
objects would be used, so that figures come from shapes nobody tuned the library on. Each shape
rests with its bottom at z = 0, centred in xy, and fits the Panda's 8 cm opening one way.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np
import trimesh
from trimesh.transformations import rotation_matrix


@dataclass(frozen=True)
class Shape:
    """A generated mesh, its task table kind and its named part boxes (object frame)."""

    name: str
    mesh: trimesh.Trimesh
    kind: str = "mesh"
    parts: dict[str, tuple[float, ...]] = field(default_factory=dict)  # name -> box (6,)


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _rest(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    lo, hi = mesh.bounds
    mesh.apply_translation([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
    return mesh


def _join(*meshes: trimesh.Trimesh) -> trimesh.Trimesh:
    return cast(trimesh.Trimesh, trimesh.util.concatenate(list(meshes)))


def _moved(mesh: trimesh.Trimesh, offset, axis=None, angle: float = 0.0) -> trimesh.Trimesh:
    if axis is not None:
        mesh.apply_transform(rotation_matrix(angle, axis))
    mesh.apply_translation(offset)
    return mesh


def _lying(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    return _moved(mesh, [0, 0, 0], [0, 1, 0], np.pi / 2)


def _prism(outline: np.ndarray, height: float) -> trimesh.Trimesh:
    """Extrude a star-shaped outline (S, 2) about its centroid (fan triangulation)."""
    points = np.vstack([outline.mean(axis=0), outline])
    s = len(outline)
    faces = np.array([[0, 1 + k, 1 + (k + 1) % s] for k in range(s)])
    return trimesh.creation.extrude_triangulation(points, faces, height)


def _star(rng, points: int, r_out: float, r_in: float) -> np.ndarray:
    angles = np.linspace(0, 2 * np.pi, 2 * points, endpoint=False)
    radii = np.where(np.arange(2 * points) % 2 == 0, r_out, r_in)
    return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


def _revolve(profile: list[tuple[float, float]], sections: int = 32) -> trimesh.Trimesh:
    return trimesh.creation.revolve(np.asarray(profile), sections=sections)


def box(rng):
    return Shape(
        "box", trimesh.creation.box([_u(rng, 0.04, 0.07), _u(rng, 0.03, 0.06), _u(rng, 0.03, 0.08)])
    )


def tall_box(rng):
    return Shape(
        "tall_box",
        trimesh.creation.box([_u(rng, 0.035, 0.05), _u(rng, 0.035, 0.05), _u(rng, 0.12, 0.18)]),
    )


def cylinder(rng):
    return Shape(
        "cylinder",
        trimesh.creation.cylinder(_u(rng, 0.02, 0.035), _u(rng, 0.06, 0.14), sections=24),
    )


def capsule(rng):
    return Shape(
        "capsule", _lying(trimesh.creation.capsule(_u(rng, 0.08, 0.14), _u(rng, 0.015, 0.025)))
    )


def cone(rng):
    return Shape(
        "cone", trimesh.creation.cone(_u(rng, 0.03, 0.04), _u(rng, 0.07, 0.12), sections=24)
    )


def frustum(rng):
    r0, r1, h = _u(rng, 0.025, 0.04), _u(rng, 0.015, 0.03), _u(rng, 0.06, 0.1)
    return Shape("frustum", _revolve([(0, 0), (r0, 0), (r1, h), (0, h)]))


def mug(rng):
    r, h, t = _u(rng, 0.03, 0.04), _u(rng, 0.08, 0.11), 0.005
    cup = _revolve([(0, 0), (r, 0), (r, h), (r - t, h), (r - t, 0.008), (0, 0.008)])
    handle = _moved(
        trimesh.creation.torus(0.026, 0.006, 24, 8), [r + 0.012, 0, h / 2], [1, 0, 0], np.pi / 2
    )
    parts = {
        "handle": (r + 0.002, -0.02, 0, r + 0.05, 0.02, h),
        "rim": (-r, -r, h - 0.012, r, r, h + 0.01),
    }
    return Shape("mug", _join(cup, handle), "mug", parts)


def cup(rng):
    r, h, t = _u(rng, 0.028, 0.038), _u(rng, 0.07, 0.1), 0.004
    return Shape(
        "cup",
        _revolve([(0, 0), (r * 0.8, 0), (r, h), (r - t, h), (r * 0.8 - t, 0.006), (0, 0.006)]),
    )


def small_bowl(rng):
    r, h = _u(rng, 0.05, 0.07), _u(rng, 0.04, 0.06)
    profile = [(0, 0), (r * 0.5, 0), (r, h), (r - 0.005, h), (r * 0.5 - 0.004, 0.006), (0, 0.006)]
    return Shape("small_bowl", _revolve(profile), "bowl")


def bottle(rng):
    r, h = _u(rng, 0.025, 0.035), _u(rng, 0.12, 0.17)
    profile = [(0, 0), (r, 0), (r, h * 0.6), (0.012, h * 0.8), (0.012, h), (0, h)]
    parts = {"neck": (-0.02, -0.02, h * 0.75, 0.02, 0.02, h + 0.01)}
    return Shape("bottle", _revolve(profile), "bottle", parts)


def ring(rng):
    return Shape(
        "ring", trimesh.creation.torus(_u(rng, 0.03, 0.045), _u(rng, 0.008, 0.012), 32, 10)
    )


def l_shape(rng):
    a, b, w = _u(rng, 0.08, 0.12), _u(rng, 0.05, 0.08), _u(rng, 0.025, 0.035)
    return Shape(
        "l_shape",
        _join(
            trimesh.creation.box([a, w, w]),
            _moved(trimesh.creation.box([w, b, w]), [a / 2 - w / 2, b / 2 + w / 2, 0]),
        ),
    )


def t_shape(rng):
    a, b, w = _u(rng, 0.1, 0.14), _u(rng, 0.06, 0.09), _u(rng, 0.025, 0.035)
    return Shape(
        "t_shape",
        _join(
            trimesh.creation.box([a, w, w]),
            _moved(trimesh.creation.box([w, b, w]), [0, b / 2 + w / 2, 0]),
        ),
    )


def star(rng):
    return Shape(
        "star",
        _prism(
            _star(rng, int(rng.integers(5, 8)), _u(rng, 0.04, 0.055), _u(rng, 0.02, 0.03)),
            _u(rng, 0.02, 0.04),
        ),
    )


def random_prism(rng):
    s = int(rng.integers(6, 11))
    angles = np.sort(rng.uniform(0, 2 * np.pi, s))
    radii = rng.uniform(0.02, 0.045, s)
    outline = np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
    return Shape("random_prism", _prism(outline, _u(rng, 0.03, 0.07)))


def random_hull(rng):
    points = (
        0.7
        * rng.normal(size=(30, 3))
        * [_u(rng, 0.015, 0.03), _u(rng, 0.015, 0.03), _u(rng, 0.02, 0.04)]
    )
    return Shape("random_hull", trimesh.convex.convex_hull(points))


def hex_prism(rng):
    return Shape(
        "hex_prism",
        trimesh.creation.cylinder(_u(rng, 0.022, 0.035), _u(rng, 0.05, 0.1), sections=6),
    )


def ellipsoid(rng):
    m = trimesh.creation.icosphere(3)
    m.apply_scale([_u(rng, 0.03, 0.05), _u(rng, 0.025, 0.035), _u(rng, 0.02, 0.03)])
    return Shape("ellipsoid", m)


def hammer(rng):
    length, w = _u(rng, 0.16, 0.22), _u(rng, 0.022, 0.03)
    handle = trimesh.creation.box([length, w, w])
    head = _moved(trimesh.creation.box([0.035, 0.09, 0.04]), [length / 2 + 0.0175, 0, 0.005])
    parts = {
        "handle": (-1, -1, -1, length / 2 - 0.06, 1, 1),
        "head": (length / 2 - 0.01, -1, -1, 1, 1, 1),
    }
    shape = Shape("hammer", _join(handle, head), "hammer", {})
    return Shape(shape.name, _rest(shape.mesh), shape.kind, _rested_parts(handle, head, parts))


def _rested_parts(handle, head, parts):
    # parts were given around the un-rested centre; the rest shift only moves z and x
    lo, hi = _join(handle.copy(), head.copy()).bounds
    dx, dz = -(lo[0] + hi[0]) / 2, -lo[2]
    out = {}
    for name, (x0, y0, z0, x1, y1, z1) in parts.items():
        out[name] = (x0 + dx, y0, z0 + dz, x1 + dx, y1, z1 + dz)
    return out


def dumbbell(rng):
    length, r = _u(rng, 0.12, 0.16), _u(rng, 0.012, 0.016)
    bar = _lying(trimesh.creation.cylinder(r, length, sections=16))
    ends = [
        _moved(trimesh.creation.icosphere(2, radius=0.025), [s * length / 2, 0, 0]) for s in (-1, 1)
    ]
    return Shape("dumbbell", _join(bar, *ends))


def wedge(rng):
    a, h, w = _u(rng, 0.06, 0.09), _u(rng, 0.03, 0.05), _u(rng, 0.03, 0.05)
    outline = np.array([[0, 0], [a, 0], [0, h]])
    m = trimesh.creation.extrude_triangulation(outline, np.array([[0, 1, 2]]), w)
    return Shape("wedge", _moved(m, [0, 0, 0], [1, 0, 0], np.pi / 2))


def bracket(rng):
    a, h, w = _u(rng, 0.07, 0.1), _u(rng, 0.04, 0.06), _u(rng, 0.02, 0.03)
    t = 0.012
    base = trimesh.creation.box([a, w, t])
    walls = [
        _moved(trimesh.creation.box([t, w, h]), [s * (a / 2 - t / 2), 0, h / 2 - t / 2])
        for s in (-1, 1)
    ]
    return Shape("bracket", _join(base, *walls))


def pipe(rng):
    r = _u(rng, 0.02, 0.03)
    return Shape("pipe", trimesh.creation.annulus(r - 0.005, r, _u(rng, 0.06, 0.1), sections=24))


def cross(rng):
    a, w = _u(rng, 0.08, 0.11), _u(rng, 0.022, 0.03)
    return Shape("cross", _join(trimesh.creation.box([a, w, w]), trimesh.creation.box([w, a, w])))


# Thin shapes lying on their side: 1.5-4 cm thick, 8-20 cm long (a person pinches them from
# above, across their thickness).


def rod(rng):
    r = _u(rng, 0.0075, 0.02)
    return Shape("rod", _lying(trimesh.creation.cylinder(r, _u(rng, 0.08, 0.2), sections=24)))


def thin_capsule(rng):
    r = _u(rng, 0.0075, 0.015)
    return Shape("thin_capsule", _lying(trimesh.creation.capsule(_u(rng, 0.07, 0.16), r)))


def marker(rng):
    """A felt marker: a round body, a cap a little wider at one end, a cone to the nib (its
    base a little inside the body's end, so that no vertex is shared by the two)."""
    r, length = _u(rng, 0.008, 0.011), _u(rng, 0.11, 0.14)
    cap = 0.35 * length
    body = _moved(trimesh.creation.cylinder(r, length - cap, sections=24), [0, 0, -cap / 2])
    top = _moved(
        trimesh.creation.cylinder(r + 0.0015, cap, sections=24), [0, 0, length / 2 - cap / 2]
    )
    nib = _revolve([(0, 0), (0.95 * r, 0), (0.3 * r, 0.012), (0, 0.012)], sections=24)
    nib = _moved(nib, [0, 0, -length / 2], [1, 0, 0], np.pi)
    return Shape("marker", _lying(_join(body, top, nib)))


def lying_bottle(rng):
    r, h = _u(rng, 0.015, 0.02), _u(rng, 0.12, 0.2)
    profile = [(0, 0), (r, 0), (r, h * 0.65), (0.55 * r, h * 0.8), (0.55 * r, h), (0, h)]
    return Shape("lying_bottle", _moved(_revolve(profile), [0, 0, -h / 2], [0, 1, 0], np.pi / 2))


def square_bar(rng):
    w, t = _u(rng, 0.015, 0.04), _u(rng, 0.015, 0.03)
    return Shape("square_bar", trimesh.creation.box([_u(rng, 0.08, 0.2), w, t]))


def hex_rod(rng):
    r = _u(rng, 0.009, 0.018)
    return Shape("hex_rod", _lying(trimesh.creation.cylinder(r, _u(rng, 0.08, 0.2), sections=6)))


LYING_THIN: tuple[Callable[[np.random.Generator], Shape], ...] = (
    rod, thin_capsule, marker, lying_bottle, square_bar, hex_rod,
)  # fmt: skip


GENERATORS: tuple[Callable[[np.random.Generator], Shape], ...] = (
    box, tall_box, cylinder, capsule, cone, frustum, mug, cup, small_bowl, bottle, ring, l_shape,
    t_shape, star, random_prism, random_hull, hex_prism, ellipsoid, hammer, dumbbell, wedge,
    bracket, pipe, cross, *LYING_THIN,
)  # fmt: skip


def lying_indices() -> tuple[int, ...]:
    """Indices into GENERATORS of the thin shapes that lie on their side (the capsule too)."""
    return tuple(GENERATORS.index(g) for g in (capsule, *LYING_THIN))


def make_shape(index: int, seed: int) -> Shape:
    """Shape `index` (modulo the generators) with sizes drawn from `seed`, resting at z = 0."""
    shape = GENERATORS[index % len(GENERATORS)](np.random.default_rng(seed))
    if shape.name == "hammer":
        return shape
    return Shape(shape.name, _rest(shape.mesh), shape.kind, shape.parts)


def scene_text(shape: Shape, mesh_file: str, position=(0.55, 0.0), yaw: float = 0.0) -> str:
    """A scene file with the shape on a table in front of the robot (parts as boxes)."""
    lines = [
        "[scene]",
        f'name = "{shape.name}"',
        'targets = ["target"]',
        "floor_z = -0.75",
        "",
        "[[fixture]]",
        'type = "table"',
        "position = [0.6, 0, 0]",
        "size = [0.7, 1.0]",
        "thickness = 0.04",
        "",
        "[[object]]",
        'name = "target"',
        f'mesh = "{mesh_file}"',
        f'kind = "{shape.kind}"',
        f"position = [{position[0]}, {position[1]}, 0.0]",
        f"yaw = {yaw}",
    ]
    for name, box_ in shape.parts.items():
        values = ", ".join(f"{v:.4f}" for v in box_)
        lines += ["[[object.part]]", f'name = "{name}"', f"box = [{values}]"]
    return "\n".join(lines) + "\n"


def write_shape_scene(shape: Shape, folder: Path, yaw: float = 0.0) -> Path:
    """Write `folder/NAME.obj` and `folder/NAME.toml` (the scene); returns the scene path."""
    folder.mkdir(parents=True, exist_ok=True)
    shape.mesh.export(folder / f"{shape.name}.obj")
    scene = folder / f"{shape.name}.toml"
    scene.write_text(scene_text(shape, f"{shape.name}.obj", yaw=yaw))
    return scene
