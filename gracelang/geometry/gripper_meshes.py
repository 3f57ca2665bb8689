"""A described gripper's collision geometry from its URDF, posed at an opening, in the grasp frame.

What the boxes of `gripper.gripper_model` stand for: every collision mesh and box of the links
below the gripper's base, placed by Pinocchio with the finger joints at the description's values
for that opening (mimic joints included), so that a linkage such as the Robotiq 2F-85's is swept
as it moves. `uncovered` counts what lies outside the boxes; the tests use it to check that each
shipped description's boxes enclose its gripper (docs/own-robot.md).
"""

from __future__ import annotations

import functools
import warnings
from pathlib import Path
from typing import Any, cast

import numpy as np

from gracelang.geometry.gripper import GripperModel
from gracelang.robots.urdf import package_dirs, read_urdf

_CORNERS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)


@functools.lru_cache(maxsize=8)
def _models(urdf: Path) -> tuple[Any, Any]:
    import pinocchio as pin

    with warnings.catch_warnings():  # pinocchio warns about every mesh it cannot simplify
        warnings.simplefilter("ignore")
        dirs = [str(d) for d in package_dirs(urdf)]
        model, collision, _ = pin.buildModelsFromUrdf(str(urdf), dirs)
    return model, collision


@functools.lru_cache(maxsize=8)
def _links_below(urdf: Path, base: str) -> frozenset[str]:
    """The base link and every link below it: the gripper's own links in the URDF."""
    parsed = read_urdf(urdf, str(urdf))
    below = {j.child for j in parsed.joints.values() if parsed.chain(base, j.child)}
    return frozenset({base} | below)


@functools.lru_cache(maxsize=64)
def _local_vertices(mesh_path: str, scale: tuple[float, float, float]) -> np.ndarray:
    import trimesh

    mesh = cast(trimesh.Trimesh, trimesh.load(mesh_path, force="mesh"))
    return np.asarray(mesh.vertices, dtype=np.float64) * np.asarray(scale)


def collision_vertices(gripper: GripperModel, opening: float) -> dict[str, np.ndarray]:
    """Each collision geometry of the gripper's links (name → vertices (V, 3) [m], grasp frame)
    with the fingers at `opening`. Box geometries give their 8 corners."""
    import pinocchio as pin

    described = gripper.robot.gripper
    if described.urdf is None or described.base_link is None:
        return {}
    model, collision = _models(described.urdf)
    q = pin.neutral(model)
    for name, value in gripper.finger_joint_values(opening).items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    data, geometry_data = model.createData(), collision.createData()
    pin.framesForwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, collision, geometry_data)
    links = _links_below(described.urdf, described.base_link)
    T_base_world = data.oMf[model.getFrameId(described.base_link)].inverse()
    found: dict[str, np.ndarray] = {}
    for i, geometry in enumerate(collision.geometryObjects):
        if model.frames[geometry.parentFrame].name not in links:
            continue
        if hasattr(geometry.geometry, "halfSide"):
            local = _CORNERS * np.asarray(geometry.geometry.halfSide)
        else:
            local = _local_vertices(geometry.meshPath, tuple(float(s) for s in geometry.meshScale))
        placement = T_base_world * geometry_data.oMg[i]
        in_base = local @ placement.rotation.T + placement.translation
        T = gripper.T_grasp_base
        found[geometry.name] = in_base @ T[:3, :3].T + T[:3, 3]
    return found


def uncovered(gripper: GripperModel, opening: float, tolerance: float = 3e-4) -> dict[str, int]:
    """How many vertices of each collision geometry lie outside every box of
    `gripper.hand_boxes(opening)` (grown by `tolerance`); empty when the boxes enclose all."""
    boxes = gripper.hand_boxes(opening)
    counts: dict[str, int] = {}
    for name, points in collision_vertices(gripper, opening).items():
        inside = np.zeros(len(points), dtype=bool)
        for box in boxes:
            inside |= (np.abs(points - box.center) <= box.half_extents + tolerance).all(axis=1)
        if not inside.all():
            counts[name] = int((~inside).sum())
    return counts
