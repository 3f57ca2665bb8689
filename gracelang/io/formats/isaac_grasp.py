"""GraspGen's output YAML, the Isaac Sim `isaac_grasp` format (NVlabs/GraspGen
`grasp_gen/dataset/eval_utils.py` `save_to_isaac_grasp_format`):

    format: isaac_grasp
    format_version: 1.0
    grasps:
      grasp_0: {confidence: 0.9, position: [x, y, z], orientation: {w: 1.0, xyz: [0, 0, 0]}}

GraspGen's Panda frame is ours (+z approach, +x closing; identity), in the input cloud's frame.
yaml.dump sorts the names as strings (grasp_10 before grasp_2): when every name ends in a
number we order the grasps by it, else we keep the file's order.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import cast

import numpy as np
import yaml

from gracelang.errors import GraspFormatError
from gracelang.io import files
from gracelang.io.graspset import GraspSet, checked_transforms
from gracelang.io.poses import (
    first_non_unit,
    quaternions_from_transforms,
    transforms_from_quaternions,
)

_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_Dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
_SUFFIX = re.compile(r"(\d+)$")


def read(path: Path) -> GraspSet:
    files.require_file(path)
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.load(f, Loader=_Loader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise GraspFormatError(
            path,
            f"not YAML ({getattr(e, 'problem', e)})",
            f"line {mark.line + 1}" if mark else None,
        ) from e
    except UnicodeDecodeError as e:
        raise GraspFormatError(path, "not a text file", expected="UTF-8 YAML") from e
    if not isinstance(data, dict) or data.get("format") != "isaac_grasp":
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise GraspFormatError(path, f"format {found!r}", "key 'format'", "'isaac_grasp'")
    grasps = data.get("grasps")
    if not isinstance(grasps, dict):
        raise GraspFormatError(
            path, f"a {type(grasps).__name__}", "key 'grasps'", "a mapping of grasp names to poses"
        )
    names = _ordered(list(grasps))
    rows = np.array([_row(grasps[n], path, n) for n in names], dtype=np.float64).reshape(-1, 8)
    bad = first_non_unit(rows[:, 4:8])
    if bad is not None:
        raise GraspFormatError(
            path,
            f"an orientation of norm {bad[1]:.6g}",
            f"key 'grasps/{names[bad[0]]}'",
            "a unit quaternion",
        )
    T = transforms_from_quaternions(rows[:, 1:4], rows[:, 4:8])
    confidence = rows[:, 0]
    scores = None if np.isnan(confidence).all() else confidence
    if scores is not None and np.isnan(scores).any():
        name = names[int(np.flatnonzero(np.isnan(scores))[0])]
        raise GraspFormatError(
            path,
            "no confidence",
            f"key 'grasps/{name}'",
            "a confidence for every grasp or for none",
        )
    meta = {"format": "graspgen", "source": str(path), "frame": "file", "names": names}
    return GraspSet(checked_transforms(T, path, "key 'grasps'"), scores, meta=meta)


def write(path: Path, grasps: GraspSet) -> None:
    """Names grasp_0 .. grasp_{N−1} in the grasps' order (written unsorted); confidence 1 when
    the grasps have no scores."""
    T = grasps.T_world_grasp
    q = quaternions_from_transforms(T)
    scores = grasps.scores if grasps.scores is not None else np.ones(len(T))
    entries = {
        f"grasp_{i}": {
            "confidence": float(c),
            "position": p,
            "orientation": {"w": qi[0], "xyz": qi[1:]},
        }
        for i, (c, p, qi) in enumerate(zip(scores, T[:, :3, 3].tolist(), q.tolist(), strict=True))
    }
    data = {"format": "isaac_grasp", "format_version": 1.0, "grasps": entries}
    with files.atomic_write(path) as tmp, open(tmp, "w", encoding="utf-8") as f:
        yaml.dump(data, f, Dumper=_Dumper, sort_keys=False, default_flow_style=None)


def _ordered(names: list) -> list:
    """The names by their trailing numbers when each has a different one, else as they are."""
    found = [_SUFFIX.search(str(n)) for n in names]
    numbers = [int(m.group(1)) for m in found if m]
    if len(numbers) != len(names) or len(set(numbers)) != len(numbers):
        return names
    return [names[i] for i in np.argsort(numbers, kind="stable")]


def _row(entry: object, path: Path, name: object) -> list[float]:
    """[confidence (NaN if absent), x, y, z, w, qx, qy, qz] of one entry."""
    where = f"key 'grasps/{name}'"
    expected = "confidence, position [x, y, z], orientation {w, xyz: [x, y, z]}"
    orientation = entry.get("orientation") if isinstance(entry, dict) else None
    missing = [
        k for k in ("position", "orientation") if not isinstance(entry, dict) or k not in entry
    ]
    missing += [
        f"orientation/{k}"
        for k in ("w", "xyz")
        if isinstance(orientation, dict) and k not in orientation
    ]
    if missing:
        raise GraspFormatError(path, f"no {', '.join(missing)}", where, expected)
    entry, orientation = cast(dict, entry), cast(dict, orientation)
    try:
        position = [float(v) for v in entry["position"]]
        quat = [float(orientation["w"])] + [float(v) for v in orientation["xyz"]]
        confidence = float(entry.get("confidence", np.nan))
    except (TypeError, ValueError) as e:
        raise GraspFormatError(path, f"values that are not numbers ({e})", where, expected) from e
    if len(position) != 3 or len(quat) != 4:
        raise GraspFormatError(
            path, f"position of {len(position)} and xyz of {len(quat) - 1} numbers", where, "3 each"
        )
    return [confidence, *position, *quat]
