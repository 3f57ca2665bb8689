"""Mesh files of generated shapes, kept in the user cache so that a scene name needs no files.

The simulator reads a non-library object from a mesh file (`MeshSource.path`). A generated scene
writes its shape's mesh once under `generated_meshes/` of the cache folder (gracelang.cache),
named by a hash of the file's bytes, so the same shape always finds the same file and a stale
one is never read; the write is atomic, so workers may build the same scene at once.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from gracelang.cache import cache_root, write_atomic
from gracelang.scenes.mesh_shapes import Shape
from gracelang.scenes.model import MeshSource, PartRegion


def mesh_folder() -> Path:
    """Where generated meshes are kept (not created)."""
    return cache_root() / "generated_meshes"


def cached_mesh_file(shape: Shape) -> Path:
    """The OBJ file of `shape` in the cache, written on first use."""
    data = str(shape.mesh.export(file_type="obj")).encode()
    key = hashlib.sha256(data).hexdigest()[:24]
    path = mesh_folder() / f"{shape.name}-{key}.obj"
    if not path.is_file():
        write_atomic(path, data)
    return path


def mesh_source(shape: Shape) -> MeshSource:
    """A scene object's source for `shape`: its file in the cache and its parts as boxes. A
    shape without named parts (a rod) is all `body`, so that task regions can be scored on it."""
    lo, hi = shape.mesh.bounds
    boxes = shape.parts or {"body": (*(lo - 0.001), *(hi + 0.001))}
    parts = tuple(
        PartRegion(name, "box", tuple(float(v) for v in box)) for name, box in boxes.items()
    )
    return MeshSource(str(cached_mesh_file(shape)), 1.0, parts)
