"""Object instances for the stability dataset: library kinds with random sizes, and their clouds.

An instance is a kind plus size parameters; the training kinds and the held-out kinds are disjoint
so that the held-out split measures generalisation to object kinds never seen in training.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gracelang.scenes.objects import PartedObject, make_object, object_params

TRAIN_KINDS = (
    "bottle",
    "bowl",
    "box",
    "fork",
    "knife",
    "mug",
    "pan",
    "screwdriver",
    "spatula",
    "wooden_spoon",
)
HELDOUT_KINDS = ("can", "scissors", "spoon")
SCALE_RANGE = (0.8, 1.15)  # overall size factor of an instance
PROPORTION_RANGE = (0.85, 1.15)  # extra factor per size parameter (changes proportions)
INTERNAL_TOLERANCE = 5e-4  # [m] a sampled point this deep inside another piece is not surface


@dataclass(frozen=True)
class Instance:
    """One object of the dataset: its kind and size parameters [m]."""

    kind: str
    params: dict[str, float]

    def build(self) -> PartedObject:
        return make_object(self.kind, **self.params)


def random_instance(kind: str, rng: np.random.Generator) -> Instance:
    """A kind with every size parameter scaled by a shared and an individual random factor."""
    scale = rng.uniform(*SCALE_RANGE)
    params = {
        name: round(float(value * scale * rng.uniform(*PROPORTION_RANGE)), 5)
        for name, value in sorted(object_params(kind).items())
    }
    return Instance(kind, params)


def surface_cloud(
    obj: PartedObject, count: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Points (count, 3) [m] and outward unit normals on the object's outer surface.

    Area-weighted samples on the faces of the convex pieces; samples that lie inside another piece
    (faces where pieces overlap) are dropped, so we draw extra and keep the first `count`.
    """
    mesh = obj.mesh
    triangles = np.asarray(mesh.triangles)  # (F, 3, 3)
    area = np.asarray(mesh.area_faces)
    normals_f = np.asarray(mesh.face_normals)
    kept_p, kept_n, total = [], [], 0
    while total < count:
        faces = rng.choice(len(area), size=2 * count, p=area / area.sum())
        u, v = rng.random((2, 2 * count))
        flip = u + v > 1
        u, v = np.where(flip, 1 - u, u), np.where(flip, 1 - v, v)
        tri = triangles[faces]
        points = (
            tri[:, 0] + u[:, None] * (tri[:, 1] - tri[:, 0]) + v[:, None] * (tri[:, 2] - tri[:, 0])
        )
        outer = obj.piece_distances(points).min(axis=1) > -INTERNAL_TOLERANCE
        kept_p.append(points[outer])
        kept_n.append(normals_f[faces][outer])
        total += int(outer.sum())
    return np.concatenate(kept_p)[:count], np.concatenate(kept_n)[:count]
