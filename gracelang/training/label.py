"""One chunk of the dataset: an object instance, its cloud, grasps and floating-hand labels.

The only module of the training package that imports the simulator; it runs in worker processes.
The trials run in PyBullet (the default, the labels behind the shipped weights) or in MuJoCo
(`engine`, gracelang.sim.engines).
Every chunk is fully determined by (seed, split, index), so chunks can be made in any order.

A label is 1 for a firm success (`firm`, the default: held through the shake without turning
15° or sliding 1 cm in the grip, gracelang.sim.grip) or for any success (`held`: the object
still between the fingers, the labels behind the shipped weights). Every chunk also keeps each
trial's `held` flag and its in-grip `rotation` [rad] and `slip` [m] (NaN where the hand never
closed), so either labelling can be read from it without simulating again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gracelang.geometry.gripper import DEFAULT, RobotLike, gripper_model
from gracelang.scenes.objects import PartedObject
from gracelang.sim.engines import DEFAULT_ENGINE, ENGINES
from gracelang.training.grasps import sample_grasps
from gracelang.training.objects import (
    HELDOUT_KINDS,
    TRAIN_KINDS,
    random_instance,
    surface_cloud,
)

SPLITS = {"train": 0, "heldout": 1}
# Label codes stored per grasp: 1 held (firmly, for `firm`), 0 not, -1 the sim failed.
HELD, FAILED, SIM_FAILED = 1, 0, -1
LABELS = ("firm", "held")  # what a label of 1 asks of the floating-hand trial


@dataclass(frozen=True)
class ChunkSpec:
    """What one chunk holds: `index`-th instance of a split, `grasps` grasps on it."""

    seed: int
    split: str
    index: int
    grasps: int
    cloud_points: int
    label: str = LABELS[0]
    robot: str = ""  # the gripper's robot: a shipped name or a description file; "": the Panda
    engine: str = DEFAULT_ENGINE  # one of gracelang.sim.engines.ENGINES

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
    labelled = label_object(
        instance.build(),
        spec.grasps,
        spec.cloud_points,
        rng,
        spec.label,
        spec.robot or None,
        spec.engine,
    )
    return {
        "kind": np.array(kind),
        "params": np.array(repr(sorted(instance.params.items()))),
        **labelled,
    }


def label_object(
    obj: PartedObject,
    grasps: int,
    cloud_points: int,
    rng: np.random.Generator,
    label: str = LABELS[0],
    robot: RobotLike | None = None,
    engine: str = DEFAULT_ENGINE,
) -> dict[str, np.ndarray]:
    """Cloud, grasps and floating-hand labels (`label`: one of LABELS) of any part-labelled
    object (library or mesh), by `robot`'s gripper (the Panda's by default), in `engine`'s
    floating hand (one of ENGINES)."""
    from gracelang.sim.engines import floating_lab  # the trials only in the workers

    if label not in LABELS:
        raise ValueError(f"label must be one of {', '.join(LABELS)}, not '{label}'")
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {', '.join(ENGINES)}, not '{engine}'")
    points, normals = surface_cloud(obj, cloud_points, rng)
    hand = DEFAULT if robot is None else gripper_model(robot)
    T_object_grasp, perturbed = sample_grasps(points, normals, grasps, rng, hand)
    n = len(T_object_grasp)
    labels, held = np.empty(n, np.int8), np.zeros(n, bool)
    rotation, slip = np.full(n, np.nan, np.float32), np.full(n, np.nan, np.float32)
    details = []
    with floating_lab(engine, obj, hand.robot) as lab:
        for k, T in enumerate(T_object_grasp):
            outcome = lab.trial(T)
            good = outcome.firm if label == "firm" else outcome.success
            labels[k] = (
                HELD if good else (FAILED if outcome.category != "sim_error" else SIM_FAILED)
            )
            held[k] = outcome.success
            if outcome.grip is not None:
                rotation[k], slip[k] = outcome.grip.rotation, outcome.grip.slip
            details.append(outcome.detail)
    return {
        "points": points.astype(np.float32),
        "normals": normals.astype(np.float32),
        "T_object_grasp": T_object_grasp.astype(np.float32),
        "perturbed": perturbed,
        "labels": labels,
        "held": held,
        "rotation": rotation,
        "slip": slip,
        "details": np.array(details),
    }
