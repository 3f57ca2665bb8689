"""Fit spheres that enclose the Panda's collision meshes, link by link, and write them as data.

    python -m gracelang.criteria.collision.fit_arm_spheres [--per-link 10] [--out FILE]

The example-robot-data Panda's links are capsule-like, near-convex meshes (each within 0.1 % of
its convex hull's volume); the hull is fitted, so whatever encloses it encloses the mesh. Its
surface samples (the vertices and dense area-weighted points) are clustered by k-means (seeded),
then Lloyd-like rounds move each centre to the middle of a small ball around its cluster; each
sphere's radius is the farthest surface sample of its cluster plus `MARGIN`. So every sampled
point of the surface lies inside a sphere by construction, and tests/criteria/collision/
test_arm_spheres.py checks that the union encloses the meshes. Run once by hand;
`arm_spheres.json` is what ships.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.cluster.vq import kmeans2

from gracelang.criteria.collision.arm_spheres import ARM_LINKS, SPHERES_FILE

MARGIN = 0.002  # [m] added to every radius: covers the surface between samples
SURFACE_SAMPLES = 20_000
SEED = 0


def collision_mesh_dir() -> Path:
    """The collision meshes beside the example-robot-data Panda URDF."""
    from gracelang.criteria.execution.robot import find_panda_urdf

    return find_panda_urdf().parents[1] / "meshes" / "collision"


def surface_points(mesh, n: int = SURFACE_SAMPLES) -> np.ndarray:
    """(V + n, 3) the mesh's vertices and n area-weighted samples of its faces (seeded)."""
    import trimesh

    samples, _ = trimesh.sample.sample_surface(mesh, n, seed=SEED)
    return np.concatenate([np.asarray(mesh.vertices), samples])


def enclosing_ball(points: np.ndarray, iterations: int = 300) -> np.ndarray:
    """Centre (3,) of a near-smallest ball around `points` (Bădoiu-Clarkson: step towards the
    farthest point by 1/(i+1); within a factor (1 + 1/sqrt(i)) of the optimum radius)."""
    centre = points.mean(0)
    for i in range(1, iterations + 1):
        far = points[np.linalg.norm(points - centre, axis=1).argmax()]
        centre = centre + (far - centre) / (i + 1)
    return centre


def fit_link(mesh, per_link: int, rounds: int = 15) -> tuple[np.ndarray, np.ndarray]:
    """Centres (K, 3) and radii (K,) [m] in the link frame whose union covers `mesh`.

    Lloyd-like rounds: give each surface sample to its nearest centre, then move every centre
    to the middle of a near-smallest ball around its samples, which shrinks the largest radii
    that plain k-means centroids leave.
    """
    hull = mesh.convex_hull
    surface = surface_points(hull)
    centres, _ = kmeans2(surface, per_link, seed=SEED, minit="++")
    for _ in range(rounds):
        nearest = np.linalg.norm(surface[:, None] - centres[None], axis=-1).argmin(1)
        centres = np.stack(
            [
                enclosing_ball(surface[nearest == k]) if (nearest == k).any() else centres[k]
                for k in range(per_link)
            ]
        )
    nearest = np.linalg.norm(surface[:, None] - centres[None], axis=-1).argmin(1)
    radii = np.array(
        [
            np.linalg.norm(surface[nearest == k] - centres[k], axis=1).max(initial=0.0)
            for k in range(per_link)
        ]
    )
    return centres, radii + MARGIN


def fit(per_link: int) -> dict:
    import trimesh

    folder = collision_mesh_dir()
    links = {}
    for link in ARM_LINKS:
        mesh = trimesh.load(folder / f"{link.removeprefix('panda_')}.stl", force="mesh")
        centres, radii = fit_link(mesh, per_link)
        rows = np.column_stack([centres, radii]).round(5)
        links[link] = rows.tolist()
    return {
        "source": "example-robot-data panda_description/meshes/collision/*.stl",
        "fitted_by": "python -m gracelang.criteria.collision.fit_arm_spheres",
        "per_link": per_link,
        "margin": MARGIN,
        "links": links,  # link -> [[x, y, z, radius], ...] in the link frame [m]
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-link", type=int, default=10, help="spheres per link (default 10)")
    parser.add_argument("--out", type=Path, default=SPHERES_FILE)
    args = parser.parse_args(argv)
    data = fit(args.per_link)
    args.out.write_text(json.dumps(data, indent=1) + "\n")
    total = sum(len(v) for v in data["links"].values())
    print(f"{total} spheres over {len(data['links'])} links -> {args.out}")


if __name__ == "__main__":
    main()
