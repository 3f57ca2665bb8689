"""Plain 4×4 transforms in gracelang's grasp frame: .npy (N,4,4), .npz, JSON.

.npz and JSON hold `transforms` and optionally `scores` and `widths` [m]; an .npz with one
(N,4,4) array under another key and a bare JSON list of 4×4 matrices are read as well.
"""

from __future__ import annotations

from pathlib import Path
from typing import cast

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.format import Probe
from gracelang.io.graspset import GraspSet, checked_transforms, checked_vector

MATRICES = "(N, 4, 4) transforms"


def read(path: Path) -> GraspSet:
    suffix = path.suffix.lower()
    if suffix == ".npy":
        T = files.load_npy(path)
        T = T[None] if T.shape == (4, 4) else T
        return GraspSet(checked_transforms(T, path, "array"), meta=_meta(path))
    if suffix == ".npz":
        with files.open_npz(path) as npz:
            arrays = {k: files.npz_array(npz, path, k) for k in npz.files}
    elif suffix == ".json":
        data = files.load_json(path)
        data = {"transforms": data} if isinstance(data, list) else data
        files.json_key(data, "transforms", path)  # data is a dict from here on
        arrays = {
            k: files.json_array(v, path, f"key '{k}'", "a list of numbers")
            for k, v in cast(dict, data).items()
            if k in ("transforms", "scores", "widths")
        }
    else:
        raise GraspFormatError(path, f"extension '{suffix}'", expected=".npy, .npz or .json")
    key = _transforms_key(arrays, path)
    T = checked_transforms(arrays[key], path, f"key '{key}'")
    column = {
        name: checked_vector(arrays[name], len(T), path, f"key '{name}'")
        for name in ("scores", "widths")
        if name in arrays
    }
    return GraspSet(T, column.get("scores"), column.get("widths"), _meta(path))


def write(path: Path, grasps: GraspSet) -> None:
    suffix = path.suffix.lower()
    if suffix == ".npy":
        with files.atomic_write(path) as tmp, open(tmp, "wb") as f:
            np.save(f, grasps.T_world_grasp)
        return
    arrays = {"transforms": grasps.T_world_grasp}
    arrays.update(
        {k: v for k, v in (("scores", grasps.scores), ("widths", grasps.widths)) if v is not None}
    )
    if suffix == ".npz":
        files.save_npz(path, arrays)
    elif suffix == ".json":
        files.write_json(path, {k: v.tolist() for k, v in arrays.items()})
    else:
        raise GraspFormatError(path, f"extension '{suffix}'", expected=".npy, .npz or .json")


def matches(probe: Probe) -> bool:
    if probe.shape is not None:
        return probe.shape == (4, 4) or (len(probe.shape) == 3 and probe.shape[1:] == (4, 4))
    return probe.json_list or "transforms" in probe.keys or len(probe.keys) == 1


def _transforms_key(arrays: dict[str, np.ndarray], path: Path) -> str:
    if "transforms" in arrays:
        return "transforms"
    if len(arrays) == 1:
        return next(iter(arrays))
    raise GraspFormatError(
        path, f"no key 'transforms' (keys: {', '.join(arrays) or 'none'})", expected=MATRICES
    )


def _meta(path: Path) -> dict[str, object]:
    return {"format": "matrix", "source": str(path), "frame": "file"}
