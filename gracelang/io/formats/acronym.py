"""ACRONYM's grasp files (NVlabs/acronym `acronym_tools/acronym.py` `load_grasps`), HDF5 and JSON,
and GraspGen's training JSON (`object.file`, `object.scale`, `grasps.transforms`,
`grasps.object_in_gripper`). Their grasp frame is ours (identity); poses are in the frame of the
object mesh after scaling by its scale. ACRONYM's data is CC BY-NC 4.0: we ship none of it.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.format import Probe
from gracelang.io.graspset import GraspSet, checked_transforms, checked_vector

if TYPE_CHECKING:
    import h5py

H5_TRANSFORMS = "grasps/transforms"
H5_SUCCESS = "grasps/qualities/flex/object_in_gripper"


def read_h5(path: Path) -> GraspSet:
    import h5py

    files.require_file(path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise GraspFormatError(path, "not an HDF5 file", expected="ACRONYM's .h5 layout") from e
    with f:
        T = checked_transforms(_dataset(f, path, H5_TRANSFORMS), path, f"key '{H5_TRANSFORMS}'")
        scores = None
        if H5_SUCCESS in f:
            scores = checked_vector(
                _dataset(f, path, H5_SUCCESS), len(T), path, f"key '{H5_SUCCESS}'"
            )
        meta = _meta(path, "acronym", _text(f, "object/file"), _number(f, "object/scale"))
        if "gripper/type" in f:
            meta["gripper"] = _text(f, "gripper/type")
    return GraspSet(T, scores, meta=meta)


def write_h5(
    path: Path, grasps: GraspSet, object_file: str | None = None, object_scale: float | None = None
) -> None:
    """grasps/transforms, the scores as grasps/qualities/flex/object_in_gripper (ACRONYM's are
    0/1), object/file and object/scale (given, else the grasps' own), gripper/type = panda."""
    import h5py

    with files.atomic_write(path) as tmp, h5py.File(tmp, "w") as f:
        f["grasps/transforms"] = grasps.T_world_grasp
        if grasps.scores is not None:
            f[H5_SUCCESS] = grasps.scores
        obj, scale = _object(grasps, object_file, object_scale)
        if obj is not None:
            f["object/file"] = obj
        if scale is not None:
            f["object/scale"] = scale
        f["gripper/type"] = "panda"


def read_json(path: Path) -> GraspSet:
    data = files.load_json(path)
    T = _json_transforms(files.json_key(data, "transforms", path), path, "transforms")
    scores = None
    if isinstance(data, dict) and "quality_flex_object_in_gripper" in data:
        key = "quality_flex_object_in_gripper"
        scores = checked_vector(
            files.json_array(data[key], path, f"key '{key}'", "0/1 values"),
            len(T),
            path,
            f"key '{key}'",
        )
    obj = data.get("object") if isinstance(data, dict) else None
    scale = data.get("object_scale") if isinstance(data, dict) else None
    return GraspSet(T, scores, meta=_meta(path, "acronym-json", obj, scale))


def write_json(
    path: Path, grasps: GraspSet, object_file: str | None = None, object_scale: float | None = None
) -> None:
    data: dict[str, object] = {"transforms": grasps.T_world_grasp.tolist()}
    if grasps.scores is not None:
        data["quality_flex_object_in_gripper"] = grasps.scores.tolist()
    obj, scale = _object(grasps, object_file, object_scale)
    data.update({k: v for k, v in (("object", obj), ("object_scale", scale)) if v is not None})
    files.write_json(path, data)


def read_graspgen_json(path: Path) -> GraspSet:
    data = files.load_json(path)
    grasps = files.json_key(data, "grasps", path)
    T = _json_transforms(
        files.json_key(grasps, "transforms", path, "grasps/"), path, "grasps/transforms"
    )
    scores = None
    if isinstance(grasps, dict) and "object_in_gripper" in grasps:
        where = "key 'grasps/object_in_gripper'"
        values = files.json_array(grasps["object_in_gripper"], path, where, "0/1 values")
        scores = checked_vector(values, len(T), path, where)
    obj = data.get("object") if isinstance(data, dict) else None
    file, scale = (obj.get("file"), obj.get("scale")) if isinstance(obj, dict) else (None, None)
    return GraspSet(T, scores, meta=_meta(path, "graspgen-json", file, scale))


def write_graspgen_json(
    path: Path, grasps: GraspSet, object_file: str | None = None, object_scale: float | None = None
) -> None:
    obj, scale = _object(grasps, object_file, object_scale)
    section: dict[str, object] = {"transforms": grasps.T_world_grasp.tolist()}
    if grasps.scores is not None:
        section["object_in_gripper"] = grasps.scores.tolist()
    data = {
        "object": {k: v for k, v in (("file", obj), ("scale", scale)) if v is not None},
        "grasps": section,
    }
    files.write_json(path, data)


def _json_transforms(value: object, path: Path, key: str) -> np.ndarray:
    where = f"key '{key}'"
    return checked_transforms(
        files.json_array(value, path, where, "(N, 4, 4) transforms"), path, where
    )


def _dataset(f: h5py.File, path: Path, key: str) -> np.ndarray:
    if key not in f:
        raise GraspFormatError(
            path,
            f"no dataset '{key}' (groups: {', '.join(f.keys()) or 'none'})",
            expected="ACRONYM's layout",
        )
    return f[key][()]


def _text(f: h5py.File, key: str) -> str | None:
    if key not in f:
        return None
    value = f[key][()]
    return value.decode() if isinstance(value, bytes) else str(value)


def _number(f: h5py.File, key: str) -> float | None:
    return float(f[key][()]) if key in f else None


def _meta(path: Path, fmt: str, obj: object, scale: object) -> dict[str, object]:
    meta: dict[str, object] = {"format": fmt, "source": str(path), "frame": "object"}
    if obj is not None:
        meta["object_file"] = str(obj)
    if scale is not None:
        meta["object_scale"] = float(str(scale))  # an HDF5 or JSON scalar
    return meta


def _object(grasps: GraspSet, obj: str | None, scale: float | None) -> tuple[object, object]:
    return (
        grasps.meta.get("object_file") if obj is None else obj,
        grasps.meta.get("object_scale") if scale is None else scale,
    )


def matches_json(probe: Probe) -> bool:
    return "transforms" in probe.keys and (
        "quality_flex_object_in_gripper" in probe.keys or "object" in probe.keys
    )


def matches_graspgen_json(probe: Probe) -> bool:
    return "grasps/transforms" in probe.nested
