"""The stability dataset in memory: per-instance clouds and per-grasp poses and labels.

`pack` turns a folder of chunks into one compact .npz (clouds as int16 with a 10 µm step, poses
float32), which is what the benchmark reads (the held-out split ships as `weights/heldout.npz`).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.context import Context

POINT_STEP = 1e-5  # [m] quantisation of packed cloud points (int16: ±0.33 m)
NORMAL_STEP = 1.0 / 32767  # quantisation of packed normal components


@dataclass(frozen=True)
class StabilityData:
    """I object instances and G labelled grasps (grasps in the instance's object frame)."""

    kinds: np.ndarray  # (I,) str
    points: np.ndarray  # (I, P, 3) [m] object frame
    normals: np.ndarray  # (I, P, 3) unit
    T_object_grasp: np.ndarray  # (G, 4, 4)
    labels: np.ndarray  # (G,) 1 held, 0 failed
    instance: np.ndarray  # (G,) index into the instances

    def context(self, i: int, robot: str = "panda") -> Context:
        """The context a criterion sees for instance i: its cloud with normals, world = object,
        and `robot` (a shipped name or a description file) whose gripper labelled it."""
        return Context.from_arrays(
            self.points[i].astype(np.float64),
            object_normals=self.normals[i].astype(np.float64),
            object_kind=str(self.kinds[i]),
            robot=robot,
        )

    def grasps_of(self, i: int) -> np.ndarray:
        """Indices (g,) of the grasps on instance i."""
        return np.flatnonzero(self.instance == i)


def load_chunks(folder: str | Path, split: str) -> StabilityData:
    """Read every chunk of a split, dropping grasps whose trial failed in the simulator."""
    files = sorted(Path(folder).glob(f"{split}_*.npz"))
    kinds, points, normals, poses, labels, instance = [], [], [], [], [], []
    for i, path in enumerate(files):
        with np.load(path) as z:
            keep = z["labels"] >= 0
            kinds.append(str(z["kind"]))
            points.append(z["points"])
            normals.append(z["normals"])
            poses.append(z["T_object_grasp"][keep])
            labels.append(z["labels"][keep].astype(np.int8))
            instance.append(np.full(int(keep.sum()), i))
    return StabilityData(
        np.array(kinds),
        np.stack(points),
        np.stack(normals),
        np.concatenate(poses),
        np.concatenate(labels),
        np.concatenate(instance),
    )


def pack(data: StabilityData, path: str | Path, meta: dict) -> None:
    """Write a compact .npz (no object arrays: safe to load) with a JSON metadata string."""
    if np.abs(data.points).max() >= 32767 * POINT_STEP:
        raise ValueError("cloud points beyond ±0.33 m cannot be packed")
    np.savez_compressed(
        path,
        kinds=data.kinds.astype("U32"),
        points=np.round(data.points / POINT_STEP).astype(np.int16),
        normals=np.round(data.normals / NORMAL_STEP).astype(np.int16),
        T_object_grasp=data.T_object_grasp.astype(np.float32),
        labels=data.labels.astype(np.int8),
        instance=data.instance.astype(np.int32),
        meta=np.array(json.dumps(meta, sort_keys=True)),
    )


def load_packed(path: str | Path) -> StabilityData:
    """Read a file written by `pack` (allow_pickle stays off)."""
    with np.load(path, allow_pickle=False) as z:
        return StabilityData(
            z["kinds"],
            (z["points"] * POINT_STEP).astype(np.float32),
            (z["normals"] * NORMAL_STEP).astype(np.float32),
            z["T_object_grasp"].astype(np.float64),
            z["labels"],
            z["instance"],
        )
