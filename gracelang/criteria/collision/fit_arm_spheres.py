"""Fit spheres that enclose an arm's collision meshes, link by link, and write them as data.

    python -m gracelang.criteria.collision.fit_arm_spheres [--per-link 10] [--out FILE]

writes the Panda's shipped `arm_spheres.json`; `fit_robot` fits another robot description's
chain the same way (`robot_spheres.for_robot` calls it once per arm and caches the result).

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
import warnings
from pathlib import Path

import numpy as np
from scipy.cluster.vq import kmeans2

from gracelang.criteria.collision.arm_spheres import ARM_LINKS, SPHERES_FILE
from gracelang.robots import Robot
from gracelang.robots.urdf import package_dirs, read_urdf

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


def chain_meshes(robot: Robot) -> dict[str, list[np.ndarray]]:
    """Vertices (V, 3) of the collision meshes each of the chain's joints moves, in the joint's
    frame: every mesh Pinocchio attaches to the joint (its child link and the links fixed below
    it; the gripper's own links are `collision.boxes`' job), posed by its placement and scale."""
    import pinocchio as pin
    import trimesh

    arm, gripper = robot.arm, robot.gripper
    with warnings.catch_warnings():  # pinocchio warns about every mesh it cannot simplify
        warnings.simplefilter("ignore")
        dirs = [str(d) for d in package_dirs(arm.urdf)]
        model, collision, _ = pin.buildModelsFromUrdf(str(arm.urdf), dirs)
    gripper_links: set[str] = set()
    if gripper.urdf == arm.urdf and gripper.base_link is not None:
        parsed = read_urdf(arm.urdf, str(arm.urdf))
        gripper_links = {gripper.base_link} | {
            j.child for j in parsed.joints.values() if parsed.chain(gripper.base_link, j.child)
        }
    order = [j.name for j in arm.joints]
    pieces: dict[str, list[np.ndarray]] = {name: [] for name in order}
    for geometry in collision.geometryObjects:
        joint = model.names[geometry.parentJoint]
        link = model.frames[geometry.parentFrame].name
        if joint not in pieces or link in gripper_links or not geometry.meshPath:
            continue
        mesh = trimesh.load(geometry.meshPath, force="mesh")
        vertices = np.asarray(mesh.vertices) * np.asarray(geometry.meshScale)  # type: ignore[attr-defined]
        T = np.asarray(geometry.placement.homogeneous)
        pieces[joint].append(vertices @ T[:3, :3].T + T[:3, 3])
    return pieces


def fit_robot(robot: Robot, per_link: int = 10) -> dict:
    """Spheres enclosing the meshes of `chain_meshes`, per joint, in the joint's frame."""
    import trimesh

    arm = robot.arm
    order = [j.name for j in arm.joints]
    links: dict[str, list[list[float]]] = {}
    for joint, points in chain_meshes(robot).items():
        if not points:
            links[joint] = []
            continue
        hull = trimesh.Trimesh(np.concatenate(points)).convex_hull
        centres, radii = fit_link(hull, per_link)
        links[joint] = np.column_stack([centres, radii]).round(5).tolist()
    return {
        "source": f"{robot.name}: the collision meshes of {arm.urdf.name}'s chain",
        "fitted_by": "gracelang.criteria.collision.fit_arm_spheres.fit_robot",
        "per_link": per_link,
        "margin": MARGIN,
        "order": order,  # the joints, base to tip: link k moves with joint k
        "links": links,  # joint -> [[x, y, z, radius], ...] in the joint's frame [m]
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
