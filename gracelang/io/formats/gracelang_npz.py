"""gracelang's own run file, `grasps.npz` (`OptimizationResult.save_npz`): transforms (R,4,4) in
the world, utility, expected_rank, level_satisfied, criteria (names) and p_<criterion> each.

Read as scores = utility, with level_satisfied and the p_<criterion> columns as extra columns.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.format import Probe
from gracelang.io.graspset import GraspSet, checked_transforms, checked_vector

EXTRA = ("level_satisfied", "source_index")  # per-grasp columns read besides p_<criterion>


def read(path: Path) -> GraspSet:
    with files.open_npz(path) as npz:
        T = checked_transforms(files.npz_array(npz, path, "transforms"), path, "key 'transforms'")
        utility = checked_vector(
            files.npz_array(npz, path, "utility"), len(T), path, "key 'utility'"
        )
        columns = [k for k in npz.files if k.startswith("p_") or k in EXTRA]
        extra = {k: checked_vector(npz[k], len(T), path, f"key '{k}'") for k in columns}
        criteria = (
            [str(c) for c in files.npz_array(npz, path, "criteria")]
            if ("criteria" in npz.files)
            else [k[2:] for k in columns if k.startswith("p_")]
        )
    meta = {"format": "gracelang", "source": str(path), "frame": "world", "criteria": criteria}
    return GraspSet(T, utility, meta=meta, extra=extra)


def write(path: Path, grasps: GraspSet) -> None:
    """The run file's layout; the scores are the utility (required)."""
    if grasps.scores is None:
        raise GraspFormatError(
            path,
            "the grasps have no scores",
            expected="a utility per grasp (the gracelang format's 'utility')",
        )
    named = grasps.meta.get("criteria")
    criteria = (
        list(named)
        if isinstance(named, list | tuple)
        else [k[2:] for k in grasps.extra if k.startswith("p_")]
    )
    arrays = {
        "transforms": grasps.T_world_grasp,
        "utility": grasps.scores,
        "expected_rank": -grasps.scores,
        "criteria": np.asarray([str(c) for c in criteria]),
    }
    arrays.update(grasps.extra)
    if "level_satisfied" in arrays:
        arrays["level_satisfied"] = np.asarray(arrays["level_satisfied"]).astype(np.int64)
    files.save_npz(path, arrays, compressed=True)


def matches(probe: Probe) -> bool:
    return {"transforms", "utility"} <= probe.keys
