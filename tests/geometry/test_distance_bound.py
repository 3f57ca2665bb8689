"""The distance bound: never above the true distance to the points and boxes, within a few
cells of it, and `margin` beyond the grid."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.geometry import distance_bound
from gracelang.geometry.box_distance import box_signed_distance
from gracelang.geometry.se3 import exp

CELL, MARGIN = 0.02, 0.2


def _scene(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A cloud on a sheet, and two boxes turned about random axes."""
    rng = np.random.default_rng(seed)
    points = rng.uniform([0.3, -0.3, 0.2], [0.6, 0.3, 0.2], (2000, 3))
    T = exp(torch.from_numpy(rng.normal(scale=[0.2, 0.2, 0.2, 1.0, 1.0, 1.0], size=(2, 6)))).numpy()
    T[:, :3, 3] += [0.5, 0.0, 0.5]
    return points, T, np.array([[0.1, 0.02, 0.05], [0.03, 0.2, 0.01]])


def _exact(query: np.ndarray, points: np.ndarray, T: np.ndarray, halves: np.ndarray) -> np.ndarray:
    to_points = np.linalg.norm(query[:, None] - points[None], axis=2).min(1)
    local = np.einsum("qkd,kdj->jqk", query[:, None] - T[None, :, :3, 3], T[:, :3, :3])
    to_boxes = box_signed_distance(
        tuple(torch.from_numpy(local)), tuple(torch.from_numpy(halves.T))
    ).numpy()
    return np.minimum(to_points, to_boxes.min(1).clip(min=0.0))


def test_the_bound_is_below_the_distance_and_within_four_cells_of_it():
    for seed in range(3):
        points, T, halves = _scene(seed)
        bound = distance_bound.build(points, T, halves, MARGIN, CELL)
        query = np.random.default_rng(10 + seed).uniform(
            [0.2, -0.4, 0.1], [0.8, 0.4, 0.8], (4000, 3)
        )
        exact, lower = _exact(query, points, T, halves), bound.at(query)
        assert np.all(lower <= exact + 1e-12)
        within = exact < MARGIN - 4 * CELL
        assert within.sum() > 1000
        assert np.all(exact[within] - lower[within] <= 4 * CELL)


def test_beyond_the_grid_the_bound_is_the_margin_and_inside_a_box_zero():
    points, T, halves = _scene(0)
    bound = distance_bound.build(points, T, halves, MARGIN, CELL)
    assert bound.at(np.array([[5.0, 0.0, 0.0]]))[0] == MARGIN
    assert bound.at(T[:, :3, 3]).tolist() == [0.0, 0.0]


def test_nothing_to_bound_reads_the_margin_everywhere():
    bound = distance_bound.build(
        np.zeros((0, 3)), np.zeros((0, 4, 4)), np.zeros((0, 3)), MARGIN, CELL
    )
    assert bound.at(np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])).tolist() == [MARGIN, MARGIN]
