"""The Robotiq 2F-85 (airo-models) of ur5e_2f85 and xarm7_2f85: its opening curve is the
linkage's, and its TCP and fingertips sit where the pads are."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gracelang.geometry.gripper import gripper_model

pytest.importorskip("pinocchio")
from gracelang.geometry.gripper_meshes import collision_vertices


def _pads(opening: float) -> tuple[np.ndarray, np.ndarray]:
    vertices = collision_vertices(gripper_model("ur5e_2f85"), opening)
    left = next(v for k, v in vertices.items() if k.startswith("left_inner_finger_pad"))
    right = next(v for k, v in vertices.items() if k.startswith("right_inner_finger_pad"))
    return left, right


@pytest.mark.parametrize("point", range(9))
def test_the_opening_curve_is_the_linkage_s(point: int) -> None:
    opening = gripper_model("ur5e_2f85").robot.gripper.opening_curve[point][0]
    left, right = _pads(opening)
    assert left[:, 0].mean() > 0 > right[:, 0].mean()  # the left finger is the one on +x
    assert left[:, 0].min() - right[:, 0].max() == pytest.approx(opening, abs=2e-4)


def test_the_tcp_and_the_fingertips_are_the_open_pads() -> None:
    gripper = gripper_model("ur5e_2f85")
    pad, _ = _pads(gripper.max_opening)
    assert pad[:, 2].mean() == pytest.approx(gripper.tcp_offset, abs=1e-3)
    assert pad[:, 2].max() == pytest.approx(gripper.fingertip_depth, abs=1e-3)


def test_closed_the_fingers_stop_at_the_smallest_opening() -> None:
    gripper = gripper_model("ur5e_2f85")
    assert gripper.min_opening == 0.0015
    _, left, _ = gripper.hand_boxes(0.0)
    assert left.center[0] - left.half_extents[0] == pytest.approx(0.0015 / 2)


def test_the_tcp_curve_is_where_the_pads_are_at_each_opening() -> None:
    gripper = gripper_model("ur5e_2f85")
    for opening, depth in gripper.robot.gripper.tcp_curve:
        left, right = _pads(opening)
        assert left[:, 2].mean() == pytest.approx(depth, abs=2e-4)
        assert right[:, 2].mean() == pytest.approx(depth, abs=2e-4)
        assert gripper.rise(opening) == pytest.approx(depth - gripper.tcp_offset)


def test_the_finger_boxes_reach_the_pad_tips_at_each_opening_and_no_further() -> None:
    gripper = gripper_model("ur5e_2f85")
    for opening, _ in gripper.robot.gripper.tcp_curve:
        _, left, _ = gripper.hand_boxes(opening)
        pad, _ = _pads(opening)
        tip = left.center[2] + left.half_extents[2]
        assert tip == pytest.approx(gripper.fingertip_at(opening))
        assert pad[:, 2].max() <= tip + 3e-4  # the box encloses the pad ...
        assert tip - pad[:, 2].max() < 5e-4  # ... and ends at its tip
    # fully open the finger boxes stop at the open pads' tips, 14 mm short of the closed ones
    _, open_finger, _ = gripper.hand_boxes()
    assert open_finger.center[2] + open_finger.half_extents[2] == pytest.approx(
        gripper.fingertip_depth, abs=2e-4
    )
    assert gripper.rise(gripper.min_opening) == pytest.approx(0.014, abs=5e-4)


def test_the_closing_region_follows_the_pads() -> None:
    gripper = gripper_model("ur5e_2f85")
    for opening in (gripper.max_opening, 0.04, gripper.min_opening):
        pad, _ = _pads(opening)
        assert gripper.closing_region(opening).center[2] == pytest.approx(
            pad[:, 2].mean(), abs=1e-3
        )


def _beyond_the_open_tips(opening: float) -> np.ndarray:
    """The gripper's collision vertices past its open fingertips, with the pads at `opening`."""
    gripper = gripper_model("ur5e_2f85")
    points = np.concatenate(list(collision_vertices(gripper, opening).values()))
    return points[points[:, 2] > gripper.fingertip_at() + 3e-4]


def test_the_closing_sweep_encloses_the_tips_closing_and_no_more() -> None:
    gripper = gripper_model("ur5e_2f85")
    sweep = gripper.closing_sweep()
    curve = [o for o, _ in gripper.robot.gripper.tcp_curve]
    openings = sorted({*curve, *((a + b) / 2 for a, b in itertools.pairwise(curve))})
    for opening in openings:
        points = _beyond_the_open_tips(opening)
        inside = np.zeros(len(points), dtype=bool)
        for box in sweep:
            inside |= (np.abs(points - box.center) <= box.half_extents + 3e-4).all(axis=1)
        assert inside.all(), (opening, points[~inside][:3])
    # one box per step and finger, each as deep as the tips get over its step (at its ends)
    steps = list(itertools.pairwise(curve))
    assert len(sweep) == 2 * len(steps)
    for box, (small, large) in zip(sweep, [s for s in steps for _ in (1, -1)], strict=True):
        deepest = max(_beyond_the_open_tips(o)[:, 2].max() for o in (small, large) if o < 0.086)
        assert box.center[2] + box.half_extents[2] == pytest.approx(deepest, abs=5e-4)


def test_the_closing_sweep_encloses_what_reaches_beyond_the_open_tips() -> None:
    """At each opening of the curve, every collision vertex of a finger that lies in front of
    the open tips is inside one of the closing sweep's boxes, and `tip_thickness` is how far
    they reach outwards from the pad plane."""
    gripper = gripper_model("ur5e_2f85")
    sweep = gripper.closing_sweep()
    centers = np.array([b.center for b in sweep])
    halves = np.array([b.half_extents for b in sweep])
    base = gripper.fingertip_at()
    outwards = 0.0
    for opening, _ in gripper.robot.gripper.tcp_curve:
        for name, vertices in collision_vertices(gripper, opening).items():
            ahead = vertices[vertices[:, 2] > base + 1e-4]
            if "finger" not in name or not len(ahead):
                continue
            inside = (np.abs(ahead[:, None, :] - centers[None]) <= halves[None] + 2e-4).all(-1)
            assert inside.any(axis=1).all(), (name, opening)
            outwards = max(outwards, float(ahead[:, 0].max()) - opening / 2)
    assert gripper.tip_thickness - 5e-4 < outwards <= gripper.tip_thickness
