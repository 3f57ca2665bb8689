"""graspnetAPI's `GraspGroup` arrays (`save_npy`): (N, 17) rows of
[score, width, height, depth, R (9, row-major), t (3), object_id].

graspnet's gripper frame (graspnetAPI `utils/utils.py` `plot_gripper_pro_max`): approach along
+x, fingers along ±y with their inner faces at y = ±width/2, fingertips at x = depth and the
palm at x = −0.02 (graspnetAPI#18); t is the grasp point, usually on the object's surface.
Ours: +z approach, +x closing, origin at the hand base, fingertips at FINGERTIP_DEPTH along z.
So ours' x, y, z are graspnet's y, z, x (R_ours = R_gn · P) and the fingertips coincide:

    t_ours = t_gn + (depth − FINGERTIP_DEPTH) · R_gn[:, 0]

`tests/io/test_graspnet_cube.py` checks this on a cube with gracelang's own gripper model.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.geometry.gripper import FINGERTIP_DEPTH, MAX_OPENING
from gracelang.io import files
from gracelang.io.format import Probe
from gracelang.io.graspset import GraspSet, checked_transforms

ROW = 17
# R_ours = R_gn @ P: ours' x, y, z axes are graspnet's y, z, x axes
P_GN_OURS = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
# P only permutes columns: R_gn @ P == R_gn[:, :, TO_OURS], R @ Pᵀ == R[:, :, TO_GRASPNET]
TO_OURS = np.argmax(P_GN_OURS, axis=0)  # [1, 2, 0]
TO_GRASPNET = np.argmax(P_GN_OURS, axis=1)  # [2, 0, 1]
DEFAULT_DEPTH = 0.02  # [m] graspnet's depths are 0.01 .. 0.04
DEFAULT_HEIGHT = 0.02  # [m] graspnet's GRASP_HEIGHT


def read(path: Path) -> GraspSet:
    rows = files.load_npy(path)
    if rows.ndim != 2 or rows.shape[1] != ROW or not np.issubdtype(rows.dtype, np.number):
        raise GraspFormatError(
            path,
            f"an array of shape {rows.shape} ({rows.dtype})",
            expected=f"(N, {ROW}) GraspGroup rows",
        )
    rows = rows.astype(np.float64)
    bad = ~np.isfinite(rows).all(axis=1)
    if bad.any():
        raise GraspFormatError(
            path,
            f"grasp {np.flatnonzero(bad)[0]} is not finite (NaN or inf)",
            expected="finite numbers",
        )
    T_gn = np.zeros((len(rows), 4, 4))
    T_gn[:, :3, :3] = rows[:, 4:13].reshape(-1, 3, 3)
    T_gn[:, :3, 3] = rows[:, 13:16]
    T_gn[:, 3, 3] = 1.0
    T_gn = checked_transforms(T_gn, path, "columns 4..12 (rotation)")
    depth = rows[:, 3]
    extra = {"depth": depth, "height": rows[:, 2], "object_id": rows[:, 16]}
    meta = {"format": "graspnet", "source": str(path), "frame": "file"}
    return GraspSet(from_graspnet(T_gn, depth), rows[:, 0], rows[:, 1], meta, extra)


def write(path: Path, grasps: GraspSet, depth: float | None = None) -> None:
    """Rows as graspnetAPI's `GraspGroup.from_npy` reads them, in float64. `depth` [m] (how far
    the fingertips reach past t) defaults to the grasps' own, else DEFAULT_DEPTH; widths to
    MAX_OPENING, scores to 1, heights to DEFAULT_HEIGHT and object ids to −1."""
    n = len(grasps)
    extra = grasps.extra
    depths = _column(extra.get("depth"), n, DEFAULT_DEPTH if depth is None else depth, depth)
    T_gn = to_graspnet(grasps.T_world_grasp, depths)
    rows = np.empty((n, ROW))
    rows[:, 0] = _column(grasps.scores, n, 1.0)
    rows[:, 1] = _column(grasps.widths, n, MAX_OPENING)
    rows[:, 2] = _column(extra.get("height"), n, DEFAULT_HEIGHT)
    rows[:, 3] = depths
    rows[:, 4:13] = T_gn[:, :3, :3].reshape(n, 9)
    rows[:, 13:16] = T_gn[:, :3, 3]
    rows[:, 16] = _column(extra.get("object_id"), n, -1.0)
    with files.atomic_write(path) as tmp, open(tmp, "wb") as f:
        np.save(f, rows)


def from_graspnet(T_gn: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """(N, 4, 4) grasps in our frame from graspnet poses (N, 4, 4) and depths (N,) [m]."""
    T = T_gn.copy()
    T[:, :3, :3] = T_gn[:, :3, TO_OURS]
    T[:, :3, 3] += (depth - FINGERTIP_DEPTH)[:, None] * T_gn[:, :3, 0]
    return T


def to_graspnet(T: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """The inverse of `from_graspnet`: graspnet's approach x is our z."""
    T_gn = T.copy()
    T_gn[:, :3, :3] = T[:, :3, TO_GRASPNET]
    T_gn[:, :3, 3] -= (depth - FINGERTIP_DEPTH)[:, None] * T[:, :3, 2]
    return T_gn


def matches(probe: Probe) -> bool:
    return probe.shape is not None and len(probe.shape) == 2 and probe.shape[1] == ROW


def _column(values: object, n: int, default: float, override: float | None = None) -> np.ndarray:
    if override is not None or values is None:
        return np.full(n, default if override is None else override, dtype=np.float64)
    return np.asarray(values, dtype=np.float64)
