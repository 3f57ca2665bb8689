"""The Robotiq 2F-85 (airo-models) of ur5e_2f85 and xarm7_2f85: its boxes enclose its collision
meshes over the whole travel of its linkage, and its opening curve is the linkage's."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh

from gracelang.geometry.gripper import gripper_model

pin = pytest.importorskip("pinocchio")

TOL = 3e-4  # [m] the pads' edges reach 0.3 mm past the pad plane (padding covers it)


def _models(urdf):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pin.buildModelsFromUrdf(str(urdf), str(urdf.parent))


def _mesh_vertices_in_grasp_frame(opening: float) -> tuple[dict[str, np.ndarray], float]:
    """Every collision geometry's vertices (grasp frame) at `opening`, and the pads' gap."""
    gripper = gripper_model("ur5e_2f85")
    robot = gripper.robot
    model, collision, _ = _models(robot.gripper.urdf)
    data, cdata = model.createData(), collision.createData()
    q = pin.neutral(model)
    for name, value in gripper.finger_joint_values(opening).items():
        q[model.joints[model.getJointId(name)].idx_q] = value
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, collision, cdata)
    T_grasp_base = gripper.T_grasp_base
    found: dict[str, np.ndarray] = {}
    for i, geometry in enumerate(collision.geometryObjects):
        if hasattr(geometry.geometry, "halfSide"):
            signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
            local = signs * geometry.geometry.halfSide
        else:
            mesh = trimesh.load(geometry.meshPath, force="mesh")
            local = np.asarray(mesh.vertices) * geometry.meshScale
        placement = cdata.oMg[i]
        in_base = local @ placement.rotation.T + placement.translation
        found[geometry.name] = in_base @ T_grasp_base[:3, :3].T + T_grasp_base[:3, 3]
    left = next(v for k, v in found.items() if k.startswith("left_inner_finger_pad"))
    right = next(v for k, v in found.items() if k.startswith("right_inner_finger_pad"))
    assert left[:, 0].mean() > 0 > right[:, 0].mean()  # the left finger is the one on +x
    return found, float(left[:, 0].min() - right[:, 0].max())


@pytest.mark.parametrize("point", range(9))
def test_the_boxes_enclose_the_collision_meshes_over_the_travel(point: int) -> None:
    gripper = gripper_model("ur5e_2f85")
    opening = gripper.robot.gripper.opening_curve[point][0]
    vertices, gap = _mesh_vertices_in_grasp_frame(opening)
    assert gap == pytest.approx(opening, abs=2e-4)  # the curve is the linkage's
    boxes = gripper.hand_boxes(opening)
    for name, points in vertices.items():
        inside = np.zeros(len(points), dtype=bool)
        for box in boxes:
            inside |= (np.abs(points - box.center) <= box.half_extents + TOL).all(axis=1)
        assert inside.all(), (name, opening, points[~inside][:3])


def test_the_pads_sit_in_the_closing_region_s_depth_range() -> None:
    gripper = gripper_model("ur5e_2f85")
    for opening in (gripper.max_opening, 0.0015):
        vertices, _ = _mesh_vertices_in_grasp_frame(opening)
        pad = next(v for k, v in vertices.items() if k.startswith("left_inner_finger_pad"))
        finger = gripper.hand_boxes(opening)[1]
        assert pad[:, 2].max() <= finger.center[2] + finger.half_extents[2] + TOL
    open_pads, _ = _mesh_vertices_in_grasp_frame(gripper.max_opening)
    pad = next(v for k, v in open_pads.items() if k.startswith("left_inner_finger_pad"))
    assert pad[:, 2].mean() == pytest.approx(gripper.tcp_offset, abs=1e-3)
    assert pad[:, 2].max() == pytest.approx(gripper.fingertip_depth, abs=1e-3)
