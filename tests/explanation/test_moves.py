"""Distances between two sets of grasps, with the hand's π-symmetry about its approach axis."""

from __future__ import annotations

import math

import numpy as np

from gracelang.explanation.moves import grasp_moves, rotation_angles


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _rx(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _pose(R: np.ndarray, t: tuple[float, float, float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def test_a_grasp_and_its_twin_are_the_same_grasp() -> None:
    R = _rx(0.3)
    assert rotation_angles(R, R @ _rz(math.pi)) < 1e-7
    assert abs(rotation_angles(R, R @ _rx(0.25)) - 0.25) < 1e-7
    assert abs(rotation_angles(R, R @ _rz(math.pi - 0.2)) - 0.2) < 1e-7


def test_ith_and_nearest_pairs() -> None:
    a = np.stack([_pose(np.eye(3), (0, 0, 0)), _pose(np.eye(3), (0.1, 0, 0))])
    b = np.stack(
        [
            _pose(_rx(0.5), (0.1, 0.01, 0)),
            _pose(np.eye(3), (0, 0, 0.02)),
            _pose(np.eye(3), (1, 0, 0)),
        ]
    )
    moves = grasp_moves(a, b)
    np.testing.assert_allclose(moves.translation, [math.hypot(0.1, 0.01), math.hypot(0.1, 0.02)])
    np.testing.assert_allclose(moves.rotation, [0.5, 0.0], atol=1e-9)
    assert moves.nearest.tolist() == [1, 0]
    np.testing.assert_allclose(moves.nearest_translation, [0.02, 0.01])
    np.testing.assert_allclose(moves.nearest_rotation, [0.0, 0.5], atol=1e-9)
    assert len(grasp_moves(a, b[:0]).nearest) == 0
