"""CSV of positions [m] and unit quaternions in gracelang's grasp frame, one grasp a line.

The first line names the columns; we write `x,y,z,qw,qx,qy,qz` (scalar first) and `score`,
`width` [m] when the grasps have them, and read any order the header names (so
`x,y,z,qx,qy,qz,qw`, scipy's and ROS's scalar-last order, reads as well).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.graspset import GraspSet, checked_transforms, checked_vector
from gracelang.io.poses import (
    first_non_unit,
    quaternions_from_transforms,
    transforms_from_quaternions,
)

POSE = ("x", "y", "z", "qw", "qx", "qy", "qz")
OPTIONAL = ("score", "width")
EXPECTED_HEADER = "a header naming x,y,z,qw,qx,qy,qz (any order) and optionally score,width"


def read(path: Path) -> GraspSet:
    files.require_file(path)
    with open(path, encoding="utf-8", errors="replace") as f:
        header = f.readline().strip()
    names = [n.strip().lower() for n in header.split(",")]
    missing = [c for c in POSE if c not in names]
    unknown = [n for n in names if n not in POSE + OPTIONAL]
    if missing or unknown or len(set(names)) != len(names):
        what = f"missing {', '.join(missing)}" if missing else f"unknown {', '.join(unknown)}"
        what = what if missing or unknown else "repeated names"
        raise GraspFormatError(path, f"header {header[:80]!r}: {what}", "line 1", EXPECTED_HEADER)
    values = _numbers(path, len(names))
    column = {n: values[:, i] for i, n in enumerate(names)}
    quat = np.stack([column[c] for c in ("qw", "qx", "qy", "qz")], axis=1)
    position = np.stack([column[c] for c in ("x", "y", "z")], axis=1)
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        raise GraspFormatError(
            path, "not finite (NaN or inf)", f"line {np.flatnonzero(bad)[0] + 2}", "finite numbers"
        )
    bad_quat = first_non_unit(quat)
    if bad_quat is not None:
        raise GraspFormatError(
            path,
            f"a quaternion of norm {bad_quat[1]:.6g}",
            f"line {bad_quat[0] + 2}",
            "a unit quaternion (qw, qx, qy, qz)",
        )
    T = transforms_from_quaternions(position, quat)
    T = checked_transforms(T, path, "columns qw, qx, qy, qz")
    scores, widths = (
        checked_vector(column[c], len(T), path, f"column '{c}'") if c in column else None
        for c in OPTIONAL
    )
    meta = {"format": "csv", "source": str(path), "frame": "file", "columns": names}
    return GraspSet(T, scores, widths, meta)


def write(path: Path, grasps: GraspSet) -> None:
    T = grasps.T_world_grasp
    columns = [T[:, :3, 3], quaternions_from_transforms(T)]
    names = list(POSE)
    for name, values in (("score", grasps.scores), ("width", grasps.widths)):
        if values is not None:
            columns.append(values[:, None])
            names.append(name)
    with files.atomic_write(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
        f.write(",".join(names) + "\n")
        np.savetxt(f, np.hstack(columns).reshape(len(T), len(names)), fmt="%.17g", delimiter=",")


def _numbers(path: Path, width: int) -> np.ndarray:
    """(N, width) floats from the lines after the header, or an error naming the first bad line."""
    try:
        values = np.loadtxt(
            path, delimiter=",", skiprows=1, ndmin=2, dtype=np.float64, encoding="utf-8"
        )
    except ValueError as e:
        raise GraspFormatError(path, *_bad_line(path, width)) from e
    if values.size and values.shape[1] != width:
        raise GraspFormatError(
            path, f"{values.shape[1]} values", "line 2", f"{width}, one per header name"
        )
    return values.reshape(-1, width)


def _bad_line(path: Path, width: int) -> tuple[str, str, str]:
    """(problem, where, expected) of the first line that is not `width` numbers (error path)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, start=1):
            if number == 1 or not line.strip():
                continue
            cells = line.strip().split(",")
            try:
                [float(c) for c in cells]
            except ValueError:
                return f"{line.strip()[:60]!r} is not numbers", f"line {number}", f"{width} numbers"
            if len(cells) != width:
                return f"{len(cells)} values", f"line {number}", f"{width}, one per header name"
    return "unreadable", "", "numbers"
