"""The graspnet conversion checked on a cube with gracelang's own gripper model (geometry.gripper).

graspnetAPI's grasp point t lies on the object's surface and its fingers reach `depth` past it
along the approach (x_gn); the fingers' inner faces are at y_gn = ±width/2, the palm at
x_gn = −0.02 (`plot_gripper_pro_max`). A top-down graspnet grasp at the centre of a 5 cm cube's
top face with depth 2 cm and width 6 cm must therefore become, in our frame: the fingertips 2 cm
below the top face, the space between the pads on the cube, the palm and fingers clear of it.
The same test with the offset's sign flipped, or with the depth ignored, fails (checked below),
so it pins both the sign and the size of `t_ours = t_gn + (depth − 0.1122)·R_gn[:, 0]`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.geometry.gripper import FINGERTIP_DEPTH, closing_region, hand_boxes
from gracelang.io import read_grasps
from gracelang.io.formats.graspnet import P_GN_OURS, TO_GRASPNET, TO_OURS

CUBE_MIN, CUBE_MAX = np.array([0.475, 0.075, 0.0]), np.array([0.525, 0.125, 0.05])
DEPTH, WIDTH = 0.02, 0.06


def _graspnet_row(depth: float = DEPTH) -> np.ndarray:
    # x_gn = -z_world (approach), y_gn = +x_world (fingers), z_gn = -y_world; t on the top face
    R_gn = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
    t_gn = np.array([0.5, 0.1, 0.05])
    return np.concatenate([[0.8, WIDTH, 0.02, depth], R_gn.ravel(), t_gn, [0.0]])


def _world_box(T: np.ndarray, box) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """World AABB of a grasp-frame box under T (exact for the axis-aligned grasp used here)."""
    corners = box.center + box.half_extents * np.array(np.meshgrid(*[[-1, 1]] * 3)).T.reshape(-1, 3)
    world = corners @ T[:3, :3].T + T[:3, 3]
    return world.min(axis=0), world.max(axis=0)


def _overlap(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Per-axis overlap length [m] of a box with the cube."""
    return np.minimum(hi, CUBE_MAX) - np.maximum(lo, CUBE_MIN)


def _check_on_cube(T: np.ndarray) -> None:
    region_lo, region_hi = _world_box(T, closing_region(WIDTH))
    assert (_overlap(region_lo, region_hi) > 0.005).all(), "the pads do not close on the cube"
    for box in hand_boxes(WIDTH):
        lo, hi = _world_box(T, box)
        assert (_overlap(lo, hi) <= 1e-9).any(), f"{box.name} goes into the cube"
    tip_z = T[2, 3] - FINGERTIP_DEPTH  # the approach is -z_world
    np.testing.assert_allclose(tip_z, CUBE_MAX[2] - DEPTH, atol=1e-12)


def test_converted_graspnet_grasp_closes_on_the_cube(tmp_path: Path) -> None:
    np.save(tmp_path / "cube.npy", _graspnet_row()[None])
    T = read_grasps(tmp_path / "cube.npy").T_world_grasp[0]
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-12)  # approach down
    np.testing.assert_allclose(T[:3, 0], [1, 0, 0], atol=1e-12)  # closing along world x
    _check_on_cube(T)


def test_the_cube_check_rejects_a_flipped_sign_and_an_ignored_depth() -> None:
    row = _graspnet_row()
    R_gn, t_gn = row[4:13].reshape(3, 3), row[13:16]
    for t in (t_gn - (DEPTH - FINGERTIP_DEPTH) * R_gn[:, 0], t_gn - FINGERTIP_DEPTH * R_gn[:, 0]):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R_gn @ P_GN_OURS, t
        try:
            _check_on_cube(T)
        except AssertionError:
            continue
        raise AssertionError(f"a wrong conversion (hand base at {t}) passed the cube check")


def test_graspnets_own_finger_tips_land_on_ours(tmp_path: Path) -> None:
    # plot_gripper_pro_max: the fingertips at x_gn = depth, their inner faces at y_gn = ±width/2
    row = _graspnet_row()
    R_gn, t_gn = row[4:13].reshape(3, 3), row[13:16]
    tips_gn = t_gn[:, None] + R_gn @ np.array([[DEPTH, WIDTH / 2, 0.0], [DEPTH, -WIDTH / 2, 0.0]]).T
    np.save(tmp_path / "cube.npy", row[None])
    T = read_grasps(tmp_path / "cube.npy").T_world_grasp[0]
    ours = np.array(
        [[WIDTH / 2, 0.0, FINGERTIP_DEPTH, 1.0], [-WIDTH / 2, 0.0, FINGERTIP_DEPTH, 1.0]]
    )
    np.testing.assert_allclose((T @ ours.T)[:3], tips_gn, atol=1e-12)


def test_the_column_permutation_is_the_documented_p() -> None:
    R = np.arange(18.0).reshape(2, 3, 3)
    assert np.array_equal(R[:, :, TO_OURS], R @ P_GN_OURS)
    assert np.array_equal(R[:, :, TO_GRASPNET], R @ P_GN_OURS.T)
