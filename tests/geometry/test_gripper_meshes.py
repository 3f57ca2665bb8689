"""Every shipped gripper's boxes enclose its URDF's collision geometry at every opening."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from gracelang.geometry.gripper import gripper_model
from gracelang.robots import shipped_names

pytest.importorskip("pinocchio")
from gracelang.geometry.gripper_meshes import collision_vertices, uncovered


def _openings(name: str) -> list[float]:
    """The opening curve's points and the midpoints between them."""
    points = [o for o, _ in gripper_model(name).robot.gripper.opening_curve]
    return sorted({*points, *((a + b) / 2 for a, b in itertools.pairwise(points))})


@pytest.mark.parametrize("name", shipped_names())
def test_the_boxes_enclose_the_collision_geometry_over_the_travel(name: str) -> None:
    gripper = gripper_model(name)
    for opening in [0.0, *_openings(name)]:
        assert collision_vertices(gripper, opening), name  # the gripper has geometry to check
        assert uncovered(gripper, opening) == {}, (name, opening)


def test_a_box_too_small_is_caught() -> None:
    real = gripper_model("ur5e_2f85")
    thin = dataclasses.replace(real, finger_thickness=0.028)
    assert uncovered(thin, real.min_opening)  # closed, the outer fingers stand out
    low = dataclasses.replace(real, palm_half_extents=real.palm_half_extents * [1, 1, 0.9])
    assert uncovered(low, real.max_opening)


def test_the_panda_fingers_move_with_the_opening() -> None:
    gripper = gripper_model("panda")
    shut, wide = collision_vertices(gripper, 0.0), collision_vertices(gripper, 0.08)
    left = next(k for k in shut if k.startswith("panda_leftfinger"))
    assert np.mean(wide[left][:, 0]) - np.mean(shut[left][:, 0]) == pytest.approx(0.04)


def test_a_linkage_s_fingers_without_their_rise_are_caught() -> None:
    real = gripper_model("ur5e_2f85")
    flat = dataclasses.replace(
        real.robot.gripper,
        tcp_curve=tuple((o, real.tcp_offset) for o, _ in real.robot.gripper.tcp_curve),
    )
    still = dataclasses.replace(real, robot=dataclasses.replace(real.robot, gripper=flat))
    assert uncovered(real, real.min_opening) == {}
    assert uncovered(still, real.min_opening)  # closed, the pads stand out past the open tips


def test_parallel_fingers_do_not_rise() -> None:
    panda = gripper_model("panda")
    assert all(panda.rise(o) == 0.0 for o in (0.0, 0.04, 0.08))
