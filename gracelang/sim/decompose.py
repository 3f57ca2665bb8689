"""Convex decomposition of a user's mesh for PyBullet (its own VHACD), cached on disk.

PyBullet collides a concave mesh stably only as a compound of convex hulls. VHACD takes seconds
per mesh, so its pieces are kept under the cache folder, keyed by the file's bytes, the scale and
the settings: a second build of the same scene reads them back in milliseconds. A mesh that is
already convex (its hull within 2 % of its volume) is one piece and needs no VHACD.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pybullet as pb
import trimesh

from gracelang.scenes.meshes import assemble, part_files, read_mesh
from gracelang.scenes.model import MeshSource, ObjectSpec
from gracelang.scenes.objects import PartedObject, make_object
from gracelang.sim._quiet import quiet_stdout

CACHE_ENV = "GRACELANG_CACHE"
VHACD_SETTINGS = {"resolution": 100_000, "concavity": 0.0015, "maxNumVerticesPerCH": 48}
_VERSION = "vhacd-1"  # bump when the settings or the file layout change
CONVEX_TOLERANCE = 1.02  # hull volume / mesh volume below this: treat as convex


def cache_folder() -> Path:
    """Where decompositions are kept: $GRACELANG_CACHE, else ~/.cache/gracelang."""
    base = os.environ.get(CACHE_ENV) or Path.home() / ".cache" / "gracelang"
    return Path(base) / "vhacd"


def object_model(spec: ObjectSpec) -> PartedObject:
    """The part-labelled model of any scene object: library kind, or a user's mesh file."""
    if spec.source is None:
        return make_object(spec.kind, **spec.params)
    return mesh_model(spec.source, spec.kind, spec.mass)


@functools.lru_cache(maxsize=64)
def mesh_model(source: MeshSource, kind: str, mass: float | None = None) -> PartedObject:
    """A user's mesh as convex pieces tagged with parts (decomposition cached on disk)."""
    pieces = []
    for part, path in part_files(source):
        pieces += [(part, v) for v in convex_pieces(path, source.scale)]
    return assemble(kind, source, pieces, mass)


def convex_pieces(path: str, scale: float) -> list[np.ndarray]:
    """(V, 3) vertex arrays [m] of the convex pieces of a mesh file, from the cache if there."""
    key = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:24]
    cached = cache_folder() / f"{key}-{scale:.9g}-{_VERSION}.npz"
    if cached.is_file():
        with np.load(cached) as data:
            return [data[f"piece{k}"] for k in range(len(data.files))]
    mesh = read_mesh(path, scale)
    pieces = _decompose(mesh)
    cached.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=cached.parent, suffix=".npz", delete=False) as f:
        arrays: dict[str, Any] = {f"piece{k}": v for k, v in enumerate(pieces)}
        np.savez(f, **arrays)
    os.replace(f.name, cached)  # atomic: a crash never leaves half a cache entry
    return pieces


def _decompose(mesh: trimesh.Trimesh) -> list[np.ndarray]:
    hull = mesh.convex_hull
    if mesh.is_watertight and mesh.volume > 0 and hull.volume / mesh.volume < CONVEX_TOLERANCE:
        return [np.asarray(hull.vertices)]
    with tempfile.TemporaryDirectory(prefix="gracelang_vhacd_") as folder:
        source, target = Path(folder) / "in.obj", Path(folder) / "out.obj"
        mesh.export(source)
        with quiet_stdout():
            pb.vhacd(str(source), str(target), str(Path(folder) / "log.txt"), **VHACD_SETTINGS)
        parts = _read_groups(target)
    return parts or [np.asarray(hull.vertices)]


def _read_groups(path: Path) -> list[np.ndarray]:
    """The vertices of each `o` group of VHACD's OBJ output (at least 4 each)."""
    groups: list[list[list[float]]] = []
    for line in path.read_text().splitlines():
        if line.startswith("o "):
            groups.append([])
        elif line.startswith("v ") and groups:
            groups[-1].append([float(x) for x in line.split()[1:4]])
    return [np.asarray(g) for g in groups if len(g) >= 4]
