"""Contact-GraspNet's saved predictions (NVlabs/contact_graspnet `inference.py`):
`np.savez(pred_grasps_cam=..., scores=..., contact_pts=...)`, each a dict keyed by segment id
(−1 without a segmentation map), so the archive holds pickles.

Poses are in the OpenCV camera frame (x right, y down, z forward); `build_6d_grasp` makes them
as R = [b, a × b, a], t = c + (w/2)·b − 0.1034·a (c a finger's contact, b the closing and a the
approach direction): our frame exactly. Widths are not saved; we derive w = 2·b·(t − c).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.errors import GraspFormatError
from gracelang.geometry.gripper import MAX_OPENING, TCP_OFFSET
from gracelang.io import files
from gracelang.io.format import Probe
from gracelang.io.graspset import GraspSet, checked_transforms, checked_vector

KEYS = ("pred_grasps_cam", "scores", "contact_pts")


def read(path: Path) -> GraspSet:
    with files.open_npz(path, allow_pickle=True) as npz:
        present = [k for k in KEYS if k != "contact_pts" or k in npz.files]  # contacts optional
        by_key = {key: _segments(npz, path, key) for key in present}
    grasps = by_key["pred_grasps_cam"]
    segments = sorted(grasps)
    for key, values in by_key.items():
        if sorted(values) != segments:
            raise GraspFormatError(
                path,
                f"segments {sorted(values)}",
                f"key '{key}'",
                f"the segments of 'pred_grasps_cam': {segments}",
            )
    where = "key 'pred_grasps_cam'"
    T = checked_transforms(_stack(grasps, segments, (4, 4), path, where), path, where)
    scores = checked_vector(
        _stack(by_key["scores"], segments, (), path, "key 'scores'"), len(T), path, "key 'scores'"
    )
    widths = None
    if "contact_pts" in by_key:
        contacts = _stack(by_key["contact_pts"], segments, (3,), path, "key 'contact_pts'")
        widths = 2.0 * np.einsum("ni,ni->n", T[:, :3, 0], T[:, :3, 3] - contacts)
    counts = [len(grasps[s]) for s in segments]
    segment = np.repeat(np.array(segments, dtype=np.float64), counts)
    meta = {"format": "contact-graspnet", "source": str(path), "frame": "camera (OpenCV)"}
    return GraspSet(T, scores, widths, meta, {"segment": segment})


def write(path: Path, grasps: GraspSet, segment: int = -1) -> None:
    """The three dicts as Contact-GraspNet saves them, keyed by the grasps' own segment ids
    (else `segment`); contact points from the widths (else MAX_OPENING), scores default 1."""
    T = grasps.T_world_grasp
    widths = grasps.widths if grasps.widths is not None else np.full(len(T), MAX_OPENING)
    scores = grasps.scores if grasps.scores is not None else np.ones(len(T))
    contacts = T[:, :3, 3] + TCP_OFFSET * T[:, :3, 2] - 0.5 * widths[:, None] * T[:, :3, 0]
    ids = grasps.extra.get("segment", np.full(len(T), float(segment)))
    keys = [int(s) if float(s).is_integer() else float(s) for s in np.unique(ids)]
    pick = {k: ids == k for k in keys}
    arrays = {
        "pred_grasps_cam": {k: T[m] for k, m in pick.items()},
        "scores": {k: scores[m] for k, m in pick.items()},
        "contact_pts": {k: contacts[m] for k, m in pick.items()},
    }
    files.save_npz(path, arrays)


def matches(probe: Probe) -> bool:
    return "pred_grasps_cam" in probe.keys


def _segments(npz: np.lib.npyio.NpzFile, path: Path, key: str) -> dict:
    if key not in npz.files:
        raise GraspFormatError(
            path,
            f"no key '{key}' (keys: {', '.join(npz.files) or 'none'})",
            expected="Contact-GraspNet's pred_grasps_cam, scores, contact_pts",
        )
    value = npz[key]
    if value.dtype == object and value.shape == ():
        value = value.item()
    if isinstance(value, np.ndarray):  # saved as a plain array: one segment
        return {-1: value}
    if not isinstance(value, dict):
        raise GraspFormatError(
            path,
            f"a {type(value).__name__}",
            f"key '{key}'",
            "a dict of arrays keyed by segment id",
        )
    return value


def _stack(
    values: dict, segments: list, row: tuple[int, ...], path: Path, where: str
) -> np.ndarray:
    parts = []
    for s in segments:
        array = np.asarray(values[s])
        if (
            array.ndim != 1 + len(row)
            or array.shape[1:] != row
            or not np.issubdtype(array.dtype, np.number)
        ):
            raise GraspFormatError(
                path,
                f"segment {s}: an array of shape {array.shape} ({array.dtype})",
                where,
                f"(n, {', '.join(map(str, row))})" if row else "(n,)",
            )
        parts.append(array.astype(np.float64))
    return np.concatenate(parts) if parts else np.zeros((0, *row))
