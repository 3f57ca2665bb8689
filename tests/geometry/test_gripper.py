"""The hand boxes enclose the URDF's collision geometry of the Panda hand and fingers."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from gracelang.criteria.execution.robot import find_panda_urdf
from gracelang.geometry.gripper import (
    FINGER_MOUNT,
    MAX_OPENING,
    R_GRASP_PANDA_HAND,
    closing_region,
    hand_boxes,
)

TOL = 2e-4  # [m] finger.stl reaches 0.13 mm past the nominal pad plane (padding covers it)


def _inside(points_grasp: np.ndarray, box) -> bool:
    return bool((np.abs(points_grasp - box.center) <= box.half_extents + TOL).all())


def _urdf_finger_boxes(link: str) -> list[np.ndarray]:
    """Corners (8, 3) of each collision box of a finger link, in the finger's frame."""
    root = ET.parse(find_panda_urdf()).getroot()
    corners = []
    for col in root.find(f"link[@name='{link}']").findall("collision"):
        origin = col.find("origin")
        xyz = np.array([float(v) for v in origin.get("xyz").split()])
        rpy = [float(v) for v in origin.get("rpy").split()]
        size = np.array([float(v) for v in col.find("geometry/box").get("size").split()])
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        R = Rotation.from_euler("xyz", rpy).as_matrix()
        corners.append(xyz + (signs * size / 2) @ R.T)
    return corners


def _hand_to_grasp(points_hand: np.ndarray) -> np.ndarray:
    return points_hand @ R_GRASP_PANDA_HAND.T  # p_grasp = R_grasp_hand p_hand


def test_palm_box_encloses_the_hand_mesh():
    mesh = trimesh.load(find_panda_urdf().parents[1] / "meshes/collision/hand.stl")
    palm = hand_boxes()[0]
    assert _inside(_hand_to_grasp(np.asarray(mesh.vertices)), palm)


@pytest.mark.parametrize("opening", [0.0, 0.03, MAX_OPENING])
def test_finger_boxes_enclose_the_urdf_finger_geometry(opening):
    _, left, right = hand_boxes(opening)
    mesh = trimesh.load(find_panda_urdf().parents[1] / "meshes/collision/finger.stl")
    for link, box, side in (("panda_leftfinger", left, 1.0), ("panda_rightfinger", right, -1.0)):
        mount = np.array([0.0, side * opening / 2, FINGER_MOUNT])  # finger joint in the hand
        pieces = _urdf_finger_boxes(link)
        assert len(pieces) == 4
        for corners in pieces:
            assert _inside(_hand_to_grasp(corners + mount), box), (link, opening)
        verts = np.asarray(mesh.vertices) * [1.0, side, 1.0]  # the right finger is mirrored
        assert _inside(_hand_to_grasp(verts + mount), box)


def test_boxes_are_tight_and_the_closing_region_sits_between_the_pads():
    palm, left, right = hand_boxes(0.06)
    assert palm.half_extents[0] < 0.11 and left.half_extents[0] < 0.015
    region = closing_region(0.06)
    assert np.isclose(left.center[0] - left.half_extents[0], region.half_extents[0])
    assert np.isclose(right.center[0] + right.half_extents[0], -region.half_extents[0])
    assert 0.09 < region.center[2] < 0.11  # around the fingertips, where TCP is
