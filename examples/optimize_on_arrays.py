"""Optimize grasps with GRaCE-OPT on your own point clouds, with no simulator involved.

The arrays stand in for a segmented depth image: the object (a 4 × 4 × 12 cm box with outward
normals) and the environment (the table under it and a wall behind it). `gracelang.optimize`
samples antipodal grasps on the object and improves them against the compiled hierarchy.

Run: python examples/optimize_on_arrays.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import gracelang


def box_surface(center, half, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Points (n, 3) on the faces of an axis-aligned box and their outward normals (n, 3)."""
    half = np.asarray(half, dtype=float)
    face = rng.integers(0, 3, n)
    sign = rng.choice([-1.0, 1.0], n)
    points = rng.uniform(-1, 1, (n, 3)) * half
    points[np.arange(n), face] = sign * half[face]
    normals = np.zeros((n, 3))
    normals[np.arange(n), face] = sign
    return points + center, normals


def main() -> None:
    rng = np.random.default_rng(0)
    object_points, object_normals = box_surface([0.5, 0.0, 0.06], [0.02, 0.02, 0.06], 3000, rng)
    table = np.c_[rng.uniform(0.2, 0.8, 6000), rng.uniform(-0.3, 0.3, 6000), np.zeros(6000)]
    wall = np.c_[np.full(2000, 0.58), rng.uniform(-0.3, 0.3, 2000), rng.uniform(0, 0.4, 2000)]
    context = gracelang.Context.from_arrays(
        object_points, object_normals=object_normals, environment_points=np.r_[table, wall]
    )
    hierarchy = gracelang.compile_file(Path(__file__).with_name("optimize_on_arrays.grace"))
    result = gracelang.optimize(hierarchy, context, seed=0)
    print(f"{hierarchy}: {len(result)} grasps in {result.timings['optimization']:.2f} s")
    print(
        f"U of the samples: best {result.initial.utility.max():.3f}, "
        f"mean {result.initial.utility.mean():.3f}"
    )
    print(f"U after GRaCE-OPT: best {result.utility[0]:.3f}, mean {result.utility.mean():.3f}")
    print(result.evaluation.explain(0))


if __name__ == "__main__":
    main()
