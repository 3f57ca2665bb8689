"""A user's own mesh objects: reading and checking mesh files, and their part-labelled model.

Checks run when the scene is read, so a bad file fails before any simulation starts, with the
file named and the fix said: open meshes warn (the decomposition closes them), huge, degenerate
and wrongly scaled ones (millimetres read as metres) are errors. The convex decomposition that
PyBullet needs is done in `gracelang.sim.decompose`; this module imports no PyBullet.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import trimesh

from gracelang.errors import GraceRuntimeError
from gracelang.scenes.model import MeshSource, PartRegion
from gracelang.scenes.objects.parts import ConvexPiece, PartedObject

MESH_FORMATS = (".obj", ".stl", ".ply", ".glb", ".gltf", ".off")
MAX_FACES = 200_000
MAX_EXTENT = 2.0  # [m] larger than any graspable object
MIN_EXTENT = 0.005  # [m]


class MeshFileError(GraceRuntimeError):
    """A mesh file cannot be used; the message names the file and the fix."""

    def __init__(self, path: str, problem: str, fix: str):
        self.path, self.problem, self.fix = path, problem, fix
        super().__init__(f"{path}: {problem}; {fix}")


class MeshWarning(UserWarning):
    """A mesh file is usable but not as it should be (named file, suggested fix)."""


def read_mesh(path: str, scale: float = 1.0) -> trimesh.Trimesh:
    """The mesh of a file scaled to metres, checked; raises MeshFileError naming the fix."""
    stat = Path(path).stat()
    return _read_cached(path, scale, stat.st_mtime_ns, stat.st_size).copy()


@functools.lru_cache(maxsize=64)
def _read_cached(path: str, scale: float, mtime: int, size: int) -> trimesh.Trimesh:
    suffix = Path(path).suffix.lower()
    if suffix not in MESH_FORMATS:
        raise MeshFileError(path, f"unknown mesh format '{suffix}'", _formats_fix())
    try:
        loaded = trimesh.load(path, force="mesh", process=True)
    except Exception as e:  # trimesh raises many types for broken files
        raise MeshFileError(path, f"could not be read as a mesh ({e})", _formats_fix()) from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise MeshFileError(path, "holds no triangles", "export the object's surface as a mesh")
    mesh = loaded
    mesh.apply_scale(scale)
    check_mesh(mesh, path, scale)
    return mesh


def _formats_fix() -> str:
    return "use one of " + ", ".join(MESH_FORMATS) + " (read through trimesh)"


def check_mesh(mesh: trimesh.Trimesh, path: str, scale: float) -> None:
    """Raise for huge, degenerate or mis-scaled meshes; warn for open ones."""
    if len(mesh.faces) > MAX_FACES:
        raise MeshFileError(
            path,
            f"has {len(mesh.faces)} faces (more than {MAX_FACES})",
            "simplify it first (e.g. Blender's Decimate, or trimesh's "
            "simplify_quadric_decimation) to at most that many",
        )
    if not np.isfinite(mesh.vertices).all():
        raise MeshFileError(path, "has NaN or infinite vertices", "repair or re-export it")
    extent = float(mesh.extents.max())
    if extent > MAX_EXTENT:
        millimetres = MIN_EXTENT <= extent / 1000 <= MAX_EXTENT
        raise MeshFileError(
            path,
            f"is {extent:.3g} m across after scale = {scale:g} (larger than {MAX_EXTENT} m)",
            f"it looks like millimetres; set scale = {scale / 1000:g}"
            if millimetres
            else "check 'scale' (the object must measure 5 mm to 2 m in metres)",
        )
    if extent < MIN_EXTENT:
        raise MeshFileError(
            path,
            f"is {extent * 1000:.3g} mm across after scale = {scale:g} (smaller than 5 mm)",
            "check 'scale' (a mesh in metres needs scale = 1; one in millimetres 0.001)",
        )
    if float(np.sort(mesh.extents)[0]) < 1e-6 or mesh.area < 1e-8:
        raise MeshFileError(
            path, "is degenerate (flat or without area)", "give the object a closed volume"
        )
    if not mesh.is_watertight:
        warnings.warn(
            f"{path}: the mesh is open (not watertight); the convex decomposition closes it, "
            "but close its holes in your modeller (or trimesh.repair.fill_holes) for exact "
            "contact",
            MeshWarning,
            stacklevel=2,
        )


def part_files(source: MeshSource) -> list[tuple[str, str]]:
    """(part name, mesh file) pairs to decompose: per-part files, else the whole mesh."""
    meshes = [(p.name, p.mesh) for p in source.parts if p.shape == "mesh" and p.mesh]
    if meshes:
        return meshes
    return [(source.rest, source.path)]


@dataclass(frozen=True)
class MeshObject(PartedObject):
    """A user's object as convex pieces (from the decomposition) with optional named regions.

    Part labels: a point inside a region (box or sphere, object frame) takes its name; any
    other point takes the part of its nearest piece (per-part mesh files) or `rest`. An object
    with no parts at all is not `labelled`: its clouds carry no part labels.
    """

    source: MeshSource | None = None
    mass_kg: float | None = None

    @property
    def labelled(self) -> bool:
        return self.source is not None and self.source.labelled

    @cached_property
    def regions(self) -> tuple[PartRegion, ...]:
        parts = self.source.parts if self.source is not None else ()
        return tuple(p for p in parts if p.shape in ("box", "sphere"))

    @cached_property
    def part_names(self) -> tuple[str, ...]:
        names = [r.name for r in self.regions] + [p.part for p in self.pieces]
        return tuple(dict.fromkeys(names))

    @property
    def mass(self) -> float:
        return self.mass_kg if self.mass_kg is not None else super().mass

    def label_points(self, points_object: np.ndarray) -> np.ndarray:
        """(N,) part label of each point: its region's, else its nearest piece's."""
        labels = PartedObject.label_points(self, points_object)
        for region in reversed(self.regions):  # the first region listed wins
            inside = region_contains(region, points_object)
            labels[inside] = self.part_names.index(region.name)
        return labels


def region_contains(region: PartRegion, points: np.ndarray) -> np.ndarray:
    """(N,) True where a point (object frame) lies in a box or sphere region."""
    v = np.asarray(region.values)
    if region.shape == "box":
        return np.all((points >= v[:3]) & (points <= v[3:]), axis=1)
    return np.linalg.norm(points - v[:3], axis=1) <= v[3]


def assemble(
    kind: str, source: MeshSource, pieces: list[tuple[str, np.ndarray]], mass: float | None
) -> MeshObject:
    """The model from decomposed pieces: (part, (V, 3) vertices [m]) in the object frame.

    A piece whose centre lies in a region is tagged with the region's name (for colouring);
    labels of points are finer than pieces (`label_points`).
    """
    regions = [p for p in source.parts if p.shape in ("box", "sphere")]
    tagged = []
    for part, vertices in pieces:
        centre = vertices.mean(axis=0, keepdims=True)
        inside = [r.name for r in regions if region_contains(r, centre)[0]]
        tagged.append(ConvexPiece(vertices, inside[0] if inside else part))
    return MeshObject(kind, tuple(tagged), source=source, mass_kg=mass)
