"""The one type every reader returns and every writer takes, and the checks on what a file holds."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError

RIGID_TOLERANCE = 1e-5  # max |RᵀR − I| accepted (float32 files are ~1e-7 off)
EXACT_TOLERANCE = 1e-12  # rotations further off than this are projected onto SO(3)


@dataclass(frozen=True)
class GraspSet:
    """Grasps in gracelang's grasp frame (origin at the Panda hand base, +z approach, +x closing,
    TCP 0.1034 m along z; docs/architecture.md, Frames), in the file's order.

    `T_world_grasp` is in the world when the reader was given the camera pose of a camera-frame
    file, else in the file's own frame (ACRONYM's: the scaled mesh's; `meta["frame"]` says which).
    """

    T_world_grasp: np.ndarray  # (N, 4, 4) float64
    scores: np.ndarray | None = None  # (N,) the tool's own score (confidence, quality, utility)
    widths: np.ndarray | None = None  # (N,) [m] finger opening, where the format holds one
    meta: Mapping[str, object] = field(default_factory=dict)  # format, frame, object file, ...
    # per-grasp columns a format holds besides these (graspnet's depth, height, object_id;
    # Contact-GraspNet's segment; gracelang's level_satisfied and p_<criterion>), each (N,)
    extra: Mapping[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        T = self.T_world_grasp
        if not isinstance(T, np.ndarray) or T.ndim != 3 or T.shape[1:] != (4, 4):
            raise ValueError(f"T_world_grasp must be an (N, 4, 4) array, got {np.shape(T)}")
        if T.dtype != np.float64:
            raise ValueError(f"T_world_grasp must be float64, got {T.dtype}")
        columns = {"scores": self.scores, "widths": self.widths, **self.extra}
        for name, value in columns.items():
            if value is not None and np.shape(value)[:1] != (len(T),):
                raise ValueError(f"{name} must have {len(T)} rows, got shape {np.shape(value)}")

    def __len__(self) -> int:
        return len(self.T_world_grasp)

    def take(self, order: np.ndarray) -> GraspSet:
        """The grasps at `order` (indices), with their scores, widths and extra columns."""
        scores = None if self.scores is None else self.scores[order]
        widths = None if self.widths is None else self.widths[order]
        extra = {k: v[order] for k, v in self.extra.items()}
        return GraspSet(self.T_world_grasp[order], scores, widths, dict(self.meta), extra)


def as_grasp_set(grasps: GraspSet | np.ndarray) -> GraspSet:
    """A GraspSet as given, or one made of an (N, 4, 4) array of transforms."""
    if isinstance(grasps, GraspSet):
        return grasps
    return GraspSet(np.ascontiguousarray(grasps, dtype=np.float64))


def checked_transforms(T: np.ndarray, path: str | Path, where: str) -> np.ndarray:
    """T as (N, 4, 4) float64 rigid transforms, or a GraspFormatError naming the first bad row.

    Rotations off SO(3) by more than EXACT_TOLERANCE but within RIGID_TOLERANCE (a float32 file)
    are projected onto it, so that the criteria's rigidity check sees exact rotations.
    """
    T = np.asarray(T)
    if T.ndim != 3 or T.shape[1:] != (4, 4):
        raise GraspFormatError(path, f"shape {T.shape}", where, "(N, 4, 4) transforms")
    if not np.issubdtype(T.dtype, np.number):
        raise GraspFormatError(path, f"values of type {T.dtype}", where, "numbers")
    T = np.asarray(T, dtype=np.float64)
    finite = np.isfinite(T).all(axis=(1, 2))
    _first_bad(~finite, path, where, "is not finite (NaN or inf)", "finite numbers")
    bottom = np.abs(T[:, 3] - np.array([0.0, 0.0, 0.0, 1.0])).max(axis=1, initial=0.0)
    _first_bad(
        bottom > RIGID_TOLERANCE,
        path,
        where,
        "has a last row other than [0 0 0 1]",
        "homogeneous transforms",
    )
    error = rotation_error(T[:, :3, :3])
    _first_bad(
        error > RIGID_TOLERANCE,
        path,
        where,
        "is not a rotation",
        f"RᵀR = I and det R = 1 within {RIGID_TOLERANCE:g}",
        error,
    )
    off = error > EXACT_TOLERANCE
    if off.any():
        T = T.copy()
        T[off, :3, :3] = project_rotations(T[off, :3, :3])
        T[off, 3] = (0.0, 0.0, 0.0, 1.0)
    return T


def checked_vector(values: object, n: int, path: str | Path, where: str) -> np.ndarray:
    """(n,) finite float64 values (scores, widths), or a GraspFormatError."""
    array = np.asarray(values)
    if array.shape != (n,):
        raise GraspFormatError(path, f"shape {array.shape}", where, f"({n},), one per grasp")
    if not np.issubdtype(array.dtype, np.number) and array.dtype != np.bool_:
        raise GraspFormatError(path, f"values of type {array.dtype}", where, "numbers")
    array = array.astype(np.float64)
    _first_bad(~np.isfinite(array), path, where, "is not finite (NaN or inf)", "finite numbers")
    return array


def rotation_error(R: np.ndarray) -> np.ndarray:
    """(N,) max of |RᵀR − I| and |det R − 1| for (N, 3, 3) matrices, from the columns' dot
    products (several times faster than batched 3×3 matrix products for a million grasps)."""
    c = [np.ascontiguousarray(R[:, :, i]) for i in range(3)]  # (N, 3) each

    def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.einsum("ni,ni->n", a, b)

    error = np.abs(np.linalg.norm(np.cross(c[0], c[1]) - c[2], axis=1))  # det and handedness
    for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)):
        np.maximum(error, np.abs(dot(c[i], c[j]) - float(i == j)), out=error)
    return error


def project_rotations(R: np.ndarray) -> np.ndarray:
    """The nearest rotation to each of (N, 3, 3) nearly orthonormal matrices (polar, via SVD)."""
    u, _, vt = np.linalg.svd(R)
    return u @ vt


def _first_bad(
    bad: np.ndarray,
    path: str | Path,
    where: str,
    problem: str,
    expected: str,
    error: np.ndarray | None = None,
) -> None:
    if not bad.any():
        return
    rows = np.flatnonzero(bad)
    more = f" (and {len(rows) - 1} more)" if len(rows) > 1 else ""
    by = f" (off by {error[rows[0]]:.3g})" if error is not None else ""
    raise GraspFormatError(path, f"grasp {rows[0]}{more} {problem}{by}", where, expected)
