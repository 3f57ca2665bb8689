"""A run's grasps in other tools' formats (gracelang.io), beside its grasps.npz."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.io import GraspSet
from gracelang.optim.result import OptimizationResult


def grasp_set(result: OptimizationResult, **columns: np.ndarray) -> GraspSet:
    """The result as a gracelang.io GraspSet: scores = U, with level_satisfied and p_<criterion>
    (and any further per-grasp `columns`) as extra columns."""
    extra = {f"p_{k}": v.astype(np.float64) for k, v in result.probabilities.items()}
    extra["level_satisfied"] = result.level_satisfied.astype(np.float64)
    extra.update(columns)
    T = np.ascontiguousarray(result.grasps.detach().numpy(), dtype=np.float64)
    meta = {"criteria": list(result.evaluation.criteria), "frame": "world"}
    return GraspSet(T, result.utility.astype(np.float64), meta=meta, extra=extra)


def export_grasps(
    result: OptimizationResult, stem: Path, fmt: str, T_world_cam: np.ndarray | None = None
) -> Path:
    """Write the result as STEM-FORMAT.EXT (e.g. grasps-graspgen.yaml); `T_world_cam` for the
    formats whose poses are in a camera frame. Returns the path."""
    from gracelang.io import FORMATS, write_grasps

    path = stem.with_name(f"{stem.name}-{fmt}{FORMATS[fmt].extensions[0]}")
    return write_grasps(path, grasp_set(result), fmt, T_world_cam=T_world_cam)
