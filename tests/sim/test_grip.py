"""Firm success: the object's rise, rotation and slip in the grip, on constructed poses and in
simulated trials (a clean grasp reads firm, a pan held at the end of its handle turns)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gracelang.sim import FloatingHand, execute_grasp, reference_grasps
from gracelang.sim.grip import FIRM_ROTATION, FIRM_SLIP, Grip, grip_frame, in_hand
from gracelang.sim.handgrasps import grasp_in_object


def pose(rotvec=(0.0, 0.0, 0.0), t=(0.0, 0.0, 0.0)) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = t
    return T


LIFT = 0.15  # [m]
T_HAND0 = pose((0.3, -0.2, 1.0), (0.4, 0.1, 0.3))  # the grip at the end of closing
T_OBJECT0 = T_HAND0 @ pose((0.1, 0.2, 0.0), (0.01, -0.02, 0.03))  # the object in it
T_UP = pose(t=(0.0, 0.0, LIFT))  # the lift, world frame


def test_an_object_carried_rigidly_reads_firm():
    grip = in_hand(T_HAND0, T_OBJECT0, T_UP @ T_HAND0, T_UP @ T_OBJECT0, LIFT)
    assert grip.rise == pytest.approx(1.0)
    assert grip.rotation == pytest.approx(0.0, abs=1e-7)
    assert grip.slip == pytest.approx(0.0, abs=1e-12)
    assert grip.firm and grip.failures() == []


def test_an_object_turned_about_the_grip_centre_turns_without_sliding():
    turned = T_HAND0 @ pose((0.0, np.radians(30.0), 0.0)) @ np.linalg.inv(T_HAND0) @ T_OBJECT0
    grip = in_hand(T_HAND0, T_OBJECT0, T_UP @ T_HAND0, T_UP @ turned, LIFT)
    assert np.degrees(grip.rotation) == pytest.approx(30.0)
    assert grip.slip == pytest.approx(0.0, abs=1e-12)
    assert not grip.firm and grip.failures() == ["turned 30°"]


def test_an_object_slid_in_the_hand_slides_and_rises_less():
    down = T_HAND0 @ pose(t=(0.0, 0.0, 0.03)) @ np.linalg.inv(T_HAND0)  # 3 cm along the approach
    grip = in_hand(T_HAND0, T_OBJECT0, T_UP @ T_HAND0, T_UP @ down @ T_OBJECT0, LIFT)
    assert grip.slip == pytest.approx(0.03)
    assert grip.rotation == pytest.approx(0.0, abs=1e-7)
    assert grip.rise == pytest.approx((LIFT + down[2, 3]) / LIFT)  # the slide's world z part
    assert "slid 3.0 cm" in grip.failures()


def test_thresholds_and_a_motion_that_lifts_nothing():
    assert Grip(0.9, FIRM_ROTATION * 0.99, FIRM_SLIP * 0.99).firm
    assert not Grip(0.89, 0.0, 0.0).firm
    assert not Grip(1.0, FIRM_ROTATION, 0.0).firm
    assert not Grip(1.0, 0.0, FIRM_SLIP).firm
    flat = in_hand(T_HAND0, T_OBJECT0, T_HAND0, T_OBJECT0, 0.0)
    assert flat.rise is None and flat.firm


def test_grip_frame_is_the_tcp_moved_along_x_to_the_fingers_middle():
    T_world_tcp = pose((0.0, 0.0, 0.5), (0.1, 0.2, 0.3))
    x, y = T_world_tcp[:3, 0], T_world_tcp[:3, 1]
    centre = T_world_tcp[:3, 3]
    fingers = np.array([centre + 0.03 * x + 0.05 * y, centre - 0.01 * x + 0.05 * y])
    T_world_grip = grip_frame(T_world_tcp, fingers)
    assert np.allclose(T_world_grip[:3, :3], T_world_tcp[:3, :3])
    assert np.allclose(T_world_grip[:3, 3], centre + 0.01 * x)


def test_a_reference_grasp_reads_firm_and_a_failure_before_closing_has_no_grip(worlds):
    world = worlds("diner")
    G = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
    outcome = execute_grasp(world, G, "spatula")
    assert outcome.success and outcome.firm, outcome.grip
    assert outcome.grip is not None and outcome.grip.rise == pytest.approx(1.0, abs=0.05)
    below = G.copy()
    below[2, 3] -= 0.5  # through the table
    failed = execute_grasp(world, below, "spatula")
    assert not failed.success and failed.grip is None and not failed.firm


def test_a_pan_held_at_the_end_of_its_handle_turns_in_the_floating_hand():
    with FloatingHand("pan") as lab:
        end = lab.trial(grasp_in_object((-0.182, 0, 0.02), (0, 0, -1), (0, 1, 0)))
        near = lab.trial(grasp_in_object((-0.121, 0, 0.02), (0, 0, -1), (0, 1, 0)))
    assert end.success and not end.firm, end.grip
    assert end.grip is not None and end.grip.rise is None
    assert end.grip.rotation > FIRM_ROTATION
    assert near.success and near.firm, near.grip
