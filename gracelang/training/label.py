"""One chunk of the dataset: an object instance, its cloud, grasps and floating-hand labels.

The only module of the training package that imports the simulator; it runs in worker processes.
Every chunk is fully determined by (seed, split, index), so chunks can be made in any order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gracelang.scenes.objects import PartedObject
from gracelang.training.grasps import sample_grasps
from gracelang.training.objects import (
    HELDOUT_KINDS,
    TRAIN_KINDS,
    random_instance,
    surface_cloud,
)

SPLITS = {"train": 0, "heldout": 1}
# Label codes stored per grasp: 1 held, 0 dropped or collided on the way in, -1 the sim failed.
HELD, FAILED, SIM_FAILED = 1, 0, -1


@dataclass(frozen=True)
class ChunkSpec:
    """What one chunk holds: `index`-th instance of a split, `grasps` grasps on it."""

    seed: int
    split: str
    index: int
    grasps: int
    cloud_points: int

    @property
    def kinds(self) -> tuple[str, ...]:
        return TRAIN_KINDS if self.split == "train" else HELDOUT_KINDS

    def rng(self) -> np.random.Generator:
        return np.random.default_rng([self.seed, SPLITS[self.split], self.index])


def make_chunk(spec: ChunkSpec) -> dict[str, np.ndarray]:
    """Build the instance, sample its cloud and grasps, label each grasp in the floating hand."""
    rng = spec.rng()
    kind = spec.kinds[spec.index % len(spec.kinds)]
    instance = random_instance(kind, rng)
    labelled = label_object(instance.build(), spec.grasps, spec.cloud_points, rng)
    return {
        "kind": np.array(kind),
        "params": np.array(repr(sorted(instance.params.items()))),
        **labelled,
    }


def label_object(
    obj: PartedObject, grasps: int, cloud_points: int, rng: np.random.Generator
) -> dict[str, np.ndarray]:
    """Cloud, grasps and floating-hand labels of any part-labelled object (library or mesh)."""
    from gracelang.sim.floating import FloatingHand  # the simulator only in the workers

    points, normals = surface_cloud(obj, cloud_points, rng)
    T_object_grasp, perturbed = sample_grasps(points, normals, grasps, rng)
    labels = np.empty(len(T_object_grasp), np.int8)
    details = []
    with FloatingHand(obj) as hand:
        for k, T in enumerate(T_object_grasp):
            outcome = hand.trial(T)
            labels[k] = (
                HELD
                if outcome.success
                else (FAILED if outcome.category != "sim_error" else SIM_FAILED)
            )
            details.append(outcome.detail)
    return {
        "points": points.astype(np.float32),
        "normals": normals.astype(np.float32),
        "T_object_grasp": T_object_grasp.astype(np.float32),
        "perturbed": perturbed,
        "labels": labels,
        "details": np.array(details),
    }
