"""Reading a sensor's point cloud (PLY, PCD, NPY, NPZ) and poses given on the command line.

Readers are the formats' own: plyfile for PLY, pypcd4 for PCD, numpy for NPY/NPZ. Every problem
raises `SensorInputError` naming the file and what was expected; nothing is guessed silently
(NaN rows and millimetre clouds are refused with the flag that accepts them).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.errors import GraceError

CLOUD_FORMATS = (".ply", ".pcd", ".npy", ".npz")
MAX_METRES = 20.0  # [m] a cloud reaching farther than this from its origin is in millimetres


class SensorInputError(GraceError):
    """A sensor file (cloud, depth image, intrinsics, mask, pose) is not what was expected."""

    def __init__(self, path: str | Path, expected: str, got: str | None = ""):
        self.path, self.expected, self.got = str(path), expected, got
        super().__init__(f"{path}: expected {expected}" + (f"; got {got}" if got else ""))


@dataclass(frozen=True)
class SensorCloud:
    """Points of a sensor in its own frame, with optional per-point colours and labels."""

    source: str
    points: np.ndarray  # (N, 3) [m]
    colors: np.ndarray | None = None  # (N, 3) in [0, 1]
    labels: np.ndarray | None = None  # (N,) int, from the file's label field


def read_cloud(path: str | Path, scale: float = 1.0, drop_nan: bool = False) -> SensorCloud:
    """The cloud of a file, times `scale` (0.001 for millimetres), checked.

    NPZ: `points` (or `xyz`), optional `colors`, `labels`. NPY: (N, 3+) or organised (H, W, 3).
    PLY and PCD: fields x, y, z, optional rgb/red-green-blue and label.
    """
    path = Path(path)
    if not path.is_file():
        raise SensorInputError(path, "an existing point-cloud file")
    suffix = path.suffix.lower()
    readers = {".ply": _ply, ".pcd": _pcd, ".npy": _npy, ".npz": _npz}
    if suffix not in readers:
        raise SensorInputError(path, f"a cloud file ending in {', '.join(CLOUD_FORMATS)}", suffix)
    try:
        points, colors, labels = readers[suffix](path)
    except SensorInputError:
        raise
    except Exception as e:  # the readers raise many types for a broken file
        raise SensorInputError(path, f"a readable {suffix[1:].upper()} file", str(e)) from e
    return _checked(path, points * scale, colors, labels, drop_nan)


def _checked(path, points, colors, labels, drop_nan: bool) -> SensorCloud:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim == 3 and points.shape[2] >= 3:  # organised (H, W, 3)
        points = points.reshape(-1, points.shape[2])
    if points.ndim != 2 or points.shape[1] < 3:
        raise SensorInputError(path, "points of shape (N, 3)", f"shape {points.shape}")
    points = points[:, :3]
    bad = ~np.isfinite(points).all(axis=1)
    if bad.any():
        if not drop_nan:
            first = int(np.flatnonzero(bad)[0])
            raise SensorInputError(
                path,
                "finite points (pass --drop-nan to drop invalid rows)",
                f"{int(bad.sum())} rows with NaN or inf, the first at row {first}",
            )
        keep = ~bad
        points = points[keep]
        colors = None if colors is None else np.asarray(colors).reshape(-1, 3)[keep]
        labels = None if labels is None else np.asarray(labels).reshape(-1)[keep]
    if len(points) < 10:
        raise SensorInputError(path, "a cloud of at least 10 points", f"{len(points)} points")
    reach = float(np.abs(points).max())
    if reach > MAX_METRES:
        raise SensorInputError(
            path,
            f"a cloud in metres (it reaches {reach:.4g} m from its origin, beyond {MAX_METRES:g} m;"
            " it looks like millimetres: pass --units mm)",
        )
    if colors is not None:
        colors = np.asarray(colors, dtype=np.float64).reshape(len(points), 3)
        colors = colors / 255.0 if colors.max() > 1.0 else colors
    if labels is not None:
        labels = np.asarray(labels).reshape(-1).astype(np.int64)
        if len(labels) != len(points):
            raise SensorInputError(path, f"{len(points)} labels", f"{len(labels)}")
    return SensorCloud(str(path), points, colors, labels)


def _npy(path: Path):
    return np.load(path, allow_pickle=False), None, None


def _npz(path: Path):
    with np.load(path, allow_pickle=False) as data:
        key = next((k for k in ("points", "xyz") if k in data.files), None)
        if key is None:
            raise SensorInputError(path, "an array named 'points' (or 'xyz')", str(data.files))
        colors = data["colors"] if "colors" in data.files else None
        labels = data["labels"] if "labels" in data.files else None
        return data[key], colors, labels


def _ply(path: Path):
    from plyfile import PlyData

    ply = PlyData.read(str(path))
    if "vertex" not in ply:
        raise SensorInputError(path, "a PLY 'vertex' element with x, y, z")
    v = ply["vertex"].data
    names = v.dtype.names or ()
    if not {"x", "y", "z"} <= set(names):
        raise SensorInputError(path, "vertex properties x, y, z", ", ".join(names))
    points = np.column_stack([v["x"], v["y"], v["z"]])
    colors = np.column_stack([v[c] for c in ("red", "green", "blue")]) if "red" in names else None
    labels = v["label"] if "label" in names else None
    return points, colors, labels


def _pcd(path: Path):
    from pypcd4 import PointCloud

    pc = PointCloud.from_path(path)
    fields = tuple(pc.fields)
    if not {"x", "y", "z"} <= set(fields):
        raise SensorInputError(path, "PCD fields x, y, z", ", ".join(fields))
    points = pc.numpy(("x", "y", "z"))
    colors = None
    if "rgb" in fields:
        rgb = pc.numpy(("rgb",)).reshape(-1)
        colors = PointCloud.decode_rgb(rgb).astype(np.float64)
    labels = pc.numpy(("label",)).reshape(-1) if "label" in fields else None
    return points, colors, labels


def read_point_labels(path: str | Path, count: int) -> np.ndarray:
    """(N,) bool: which cloud points are the target, from an NPY of N bools or 0/1 labels."""
    path = Path(path)
    if path.suffix.lower() != ".npy" or not path.is_file():
        raise SensorInputError(path, "an existing .npy file of one label per cloud point")
    mask = np.load(path, allow_pickle=False).reshape(-1)
    if len(mask) != count:
        raise SensorInputError(path, f"{count} labels (one per point)", f"{len(mask)}")
    mask = mask.astype(bool)
    if not mask.any():
        raise SensorInputError(path, "a mask with at least one target point", "an empty mask")
    return mask


def read_pose(text: str, what: str) -> np.ndarray:
    """(4, 4) pose from `x,y,z,yaw` [m, rad] or the path of a file holding a 4×4 matrix.

    The file may be .npy or text (16 numbers, e.g. written by numpy.savetxt). `what` names the
    flag in messages (e.g. "--base").
    """
    parts = text.split(",")
    if len(parts) == 4:
        try:
            x, y, z, yaw = (float(p) for p in parts)
        except ValueError as e:
            raise SensorInputError(what, "x,y,z,yaw as four numbers", text) from e
        T = np.eye(4)
        T[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        T[:3, 3] = (x, y, z)
        return T
    path = Path(text)
    if not path.is_file():
        raise SensorInputError(what, "x,y,z,yaw or an existing file with a 4x4 matrix", text)
    try:
        loaded = np.load(path) if path.suffix == ".npy" else np.loadtxt(path, ndmin=2)
    except (ValueError, OSError) as e:
        raise SensorInputError(path, "a 4x4 matrix (.npy or text)", str(e)) from e
    values = np.asarray(loaded, dtype=np.float64).reshape(-1)
    if values.size != 16:
        raise SensorInputError(path, "a 4x4 matrix (16 numbers)", f"{values.size} numbers")
    T = values.reshape(4, 4)
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-4) or not np.allclose(T[3], [0, 0, 0, 1]):
        raise SensorInputError(path, "a rigid transform (orthonormal rotation, last row 0 0 0 1)")
    return T
