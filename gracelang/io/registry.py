"""`read_grasps` / `write_grasps`: pick a format of the catalog (named, or guessed from the file)
and apply what every format shares: pickles only when trusted, camera poses for camera-frame
files, checked transforms, atomic writes."""

from __future__ import annotations

import dataclasses
import difflib
import zipfile
from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.catalog import FORMATS
from gracelang.io.format import Format, Probe
from gracelang.io.graspset import GraspSet, as_grasp_set, checked_transforms
from gracelang.io.poses import apply_frame, inverse

_ORDER = tuple(FORMATS.values())
_SNIFF_ORDER = (*_ORDER[1:], _ORDER[0])  # the plain matrix last: it matches the most

PICKLE_WHY = (
    "stores its arrays as Python pickles, and loading a pickle runs code from the file; "
    "pass trusted=True (gracec: --trusted) only for a file you trust"
)


def read_grasps(
    path: str | Path,
    format: str | None = None,
    *,
    trusted: bool = False,
    T_world_cam: np.ndarray | None = None,
) -> GraspSet:
    """Read a grasp file into gracelang's grasp frame, in the file's order.

    Args:
        format: a name of FORMATS; None guesses it from the extension and, where several
            formats share one, from the keys or the shape inside.
        trusted: allow formats that unpickle (Contact-GraspNet's .npz).
        T_world_cam: (4, 4) pose of the camera whose frame the file's poses are in (OpenCV axes
            for Contact-GraspNet: x right, y down, z forward); the grasps come back in the
            world. Required for camera-frame formats.
    """
    path = Path(path)
    fmt = get_format(format, path) if format else guess_format(path)
    if fmt.pickled and not trusted:
        raise GraspFormatError(path, f"a {fmt.name} file {PICKLE_WHY}")
    if fmt.camera_frame and T_world_cam is None:
        raise GraspFormatError(
            path,
            f"{fmt.name} poses are in the camera frame",
            expected="the camera's pose T_world_cam (gracec: --camera-pose FILE, a 4×4 matrix)",
        )
    if T_world_cam is None:
        return fmt.read(path)
    T_world_cam = _camera_pose(T_world_cam, path)  # checked before reading a large file
    grasps = fmt.read(path)
    meta = {**grasps.meta, "frame": "world", "T_world_cam": T_world_cam.tolist()}
    return dataclasses.replace(
        grasps, T_world_grasp=apply_frame(T_world_cam, grasps.T_world_grasp), meta=meta
    )


def write_grasps(
    path: str | Path,
    grasps: GraspSet | np.ndarray,
    format: str | None = None,
    *,
    T_world_cam: np.ndarray | None = None,
    **opts: object,
) -> Path:
    """Write grasps (a GraspSet or (N, 4, 4) transforms in our frame) in a format, atomically.

    `format` None takes the extension's default (.npy/.npz/.json: matrix). With `T_world_cam`
    the poses are written in that camera's frame (required for camera-frame formats). `opts`
    go to the format's writer (graspnet: depth; acronym: object_file, object_scale;
    contact-graspnet: segment). Returns the path.
    """
    path = Path(path)
    grasps = as_grasp_set(grasps)
    fmt = get_format(format, path) if format else _default_writer(path)
    if fmt.writer is None:
        raise GraspFormatError(path, f"the {fmt.name} format is read-only")
    if fmt.camera_frame and T_world_cam is None:
        raise GraspFormatError(
            path,
            f"{fmt.name} files hold poses in a camera frame",
            expected="the camera's pose T_world_cam to write them in",
        )
    T = checked_transforms(grasps.T_world_grasp, path, "the grasps to write")
    if T_world_cam is not None:
        T = apply_frame(inverse(_camera_pose(T_world_cam, path)), T)
    if not path.parent.is_dir():
        raise GraspFormatError(path, "no such folder", expected="an existing folder")
    fmt.write(path, dataclasses.replace(grasps, T_world_grasp=T), **opts)
    return path


def get_format(name: str, path: Path | None = None) -> Format:
    if name in FORMATS:
        return FORMATS[name]
    close = difflib.get_close_matches(name, list(FORMATS), n=1)
    hint = f"did you mean '{close[0]}'? " if close else ""
    raise GraspFormatError(
        path or "", f"unknown grasp format '{name}'", expected=f"{hint}one of {', '.join(FORMATS)}"
    )


def guess_format(path: Path) -> Format:
    """The format of a file: from its extension, then (shared extensions) from its content."""
    files.require_file(path)
    suffix = path.suffix.lower()
    candidates = [f for f in _SNIFF_ORDER if suffix in f.extensions]
    if not candidates:
        known = sorted({e for f in _ORDER for e in f.extensions})
        raise GraspFormatError(
            path,
            f"no grasp format has the extension '{suffix}'",
            expected=f"one of {' '.join(known)}, or name the format",
        )
    if len(candidates) == 1:
        return candidates[0]
    probe = _probe(path)
    for fmt in candidates:
        if fmt.matches(probe):
            return fmt
    found = f"keys {', '.join(sorted(probe.keys))}" if probe.keys else f"shape {probe.shape}"
    raise GraspFormatError(
        path,
        f"not a grasp file of a known format ({found})",
        expected=f"one of {', '.join(f.name for f in candidates)}",
    )


def _default_writer(path: Path) -> Format:
    suffix = path.suffix.lower()
    for fmt in _ORDER:
        if suffix in fmt.extensions and fmt.writer is not None:
            return fmt
    raise GraspFormatError(
        path,
        f"no grasp format has the extension '{suffix}'",
        expected="a known extension, or name the format",
    )


def _probe(path: Path) -> Probe:
    suffix = path.suffix.lower()
    if suffix == ".npy":
        return Probe(shape=tuple(files.load_npy(path, mmap=True).shape))
    if suffix == ".npz":
        try:
            with zipfile.ZipFile(path) as z:  # the keys, without loading (or unpickling) any
                return Probe(keys=frozenset(n.removesuffix(".npy") for n in z.namelist()))
        except zipfile.BadZipFile as e:
            raise GraspFormatError(
                path, "not an .npz archive", expected="numpy's savez format"
            ) from e
    data = files.load_json(path)
    if isinstance(data, list):
        return Probe(json_list=True)
    if not isinstance(data, dict):
        raise GraspFormatError(
            path, f"a JSON {type(data).__name__}", expected="an object or a list of 4×4 matrices"
        )
    nested = {f"{k}/{s}" for k, v in data.items() if isinstance(v, dict) for s in v}
    return Probe(keys=frozenset(data), nested=frozenset(nested))


def _camera_pose(T_world_cam: np.ndarray, path: Path) -> np.ndarray:
    T = np.asarray(T_world_cam, dtype=np.float64)
    if T.shape != (4, 4):
        raise GraspFormatError(
            path, f"a camera pose of shape {T.shape}", "T_world_cam", "a 4×4 rigid transform"
        )
    return checked_transforms(T[None], path, "T_world_cam")[0]
