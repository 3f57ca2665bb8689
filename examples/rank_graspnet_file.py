"""Rank another tool's grasps under a rule file: a graspnetAPI `GraspGroup` file in, GraspGen's
isaac_grasp YAML out, with no simulator involved (`gracec rank` does this on a perceived scene).

The "tool" proposes grasps of the box of optimize_on_arrays.py in graspnet's convention (approach
along +x, fingers along ±y, fingertips `depth` past the grasp point) and likes the ones from
behind best, where the wall is. gracelang reads them into its own frame, evaluates them under
optimize_on_arrays.grace (clear first, then reachable) and writes them best first.

Run: python examples/rank_graspnet_file.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from optimize_on_arrays import box_surface

import gracelang

DOWN = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # approach -z, fingers along y (graspnet's R)
FROM_FRONT = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]  # approach +x, away from the wall
FROM_BEHIND = [[-1, 0, 0], [0, -1, 0], [0, 0, 1]]  # approach -x: the hand is in the wall


def graspnet_rows() -> np.ndarray:
    """(5, 17) rows: score, width, height, depth, R (row-major), t, object id."""
    proposals = [  # (score, depth [m], R, t on the box's surface)
        (0.9, 0.02, FROM_BEHIND, [0.52, 0.0, 0.06]),
        (0.8, 0.03, FROM_BEHIND, [0.52, 0.0, 0.09]),
        (0.6, 0.02, DOWN, [0.5, 0.0, 0.12]),
        (0.5, 0.03, FROM_FRONT, [0.48, 0.0, 0.06]),
        (0.4, 0.01, DOWN, [0.5, 0.0, 0.12]),
    ]
    return np.array(
        [[s, 0.06, 0.02, d, *np.ravel(R), *t, 0] for s, d, R, t in proposals], dtype=float
    )


def main() -> None:
    rng = np.random.default_rng(0)
    object_points, object_normals = box_surface([0.5, 0.0, 0.06], [0.02, 0.02, 0.06], 3000, rng)
    table = np.c_[rng.uniform(0.2, 0.8, 6000), rng.uniform(-0.3, 0.3, 6000), np.zeros(6000)]
    wall = np.c_[np.full(2000, 0.58), rng.uniform(-0.3, 0.3, 2000), rng.uniform(0, 0.4, 2000)]
    context = gracelang.Context.from_arrays(
        object_points, object_normals=object_normals, environment_points=np.r_[table, wall]
    )
    hierarchy = gracelang.compile_file(Path(__file__).with_name("optimize_on_arrays.grace"))
    with tempfile.TemporaryDirectory() as tmp:
        rank_file(hierarchy, context, Path(tmp))


def rank_file(hierarchy: gracelang.Hierarchy, context: gracelang.Context, folder: Path) -> None:
    np.save(folder / "graspnet.npy", graspnet_rows())  # what the tool wrote
    grasps = gracelang.read_grasps(folder / "graspnet.npy")  # format guessed from the shape
    evaluation = hierarchy.evaluate(grasps.T_world_grasp, context)
    utility = evaluation.utility.detach().numpy()
    order = np.argsort(-utility, kind="stable")
    print(f"{len(grasps)} grasps from {grasps.meta['format']}, ranked by {hierarchy}:")
    for rank, i in enumerate(order, start=1):
        p = {name: f"{v[i]:.2f}" for name, v in evaluation.probabilities.items()}
        print(
            f"  {rank}. file #{i + 1} (tool score {grasps.scores[i]:.1f}): U = {utility[i]:.3f} {p}"
        )
    ranked = gracelang.GraspSet(grasps.T_world_grasp[order], utility[order])
    path = gracelang.write_grasps(folder / "ranked.yaml", ranked, "graspgen")
    print(f"wrote {path.name}: {len(gracelang.read_grasps(path))} grasps, best first")


if __name__ == "__main__":
    main()
