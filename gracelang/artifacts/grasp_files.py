"""A run's grasps on disk: `NAME.npz` in gracelang's format, and other tools' formats beside it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.artifacts.folder import RunFolder
from gracelang.artifacts.run_report import RunReport
from gracelang.io import GraspSet
from gracelang.optim.result import OptimizationResult


def result_grasps(result: OptimizationResult, **columns: np.ndarray) -> GraspSet:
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
    return write_grasps(path, result_grasps(result), fmt, T_world_cam=T_world_cam)


def save_grasps(
    result: OptimizationResult,
    folder: RunFolder,
    report: RunReport,
    name: str = "grasps",
    export: str | None = None,
    T_world_cam: np.ndarray | None = None,
    **columns: np.ndarray,
) -> Path:
    """NAME.npz (every grasp of the result, with `columns` beside the standard ones) and, with
    `export`, NAME-FORMAT.EXT; both listed in the report's files. Returns the npz's path."""
    from gracelang.io import write_grasps

    path = write_grasps(folder.path(f"{name}.npz"), result_grasps(result, **columns), "gracelang")
    report.files[name] = folder.published(path)
    if export:
        exported = export_grasps(result, folder.path(name), export, T_world_cam)
        report.files[f"{name} ({export})"] = folder.published(exported)
    return path
