"""The joint-space planner on a toy 2-D problem: straight when free, around a wall otherwise."""

from __future__ import annotations

import itertools

import numpy as np

from gracelang.sim.planner import plan, segment_free


def wall(q: np.ndarray) -> bool:
    """Free unless inside a wall at |x| < 0.2 spanning y in [-1, 0.8]."""
    return not (abs(q[0]) < 0.2 and -1.0 <= q[1] <= 0.8)


def test_straight_line_when_free():
    path = plan(
        np.array([-1.0, 1.0]),
        np.array([1.0, 1.0]),
        wall,
        np.full(2, -2.0),
        np.full(2, 2.0),
        np.random.default_rng(0),
    )
    assert len(path) == 2


def test_plans_around_an_obstacle_and_every_segment_is_free():
    start, goal = np.array([-1.0, 0.0]), np.array([1.0, 0.0])
    assert not segment_free(start, goal, wall)
    path = plan(
        start,
        goal,
        wall,
        np.full(2, -2.0),
        np.full(2, 2.0),
        np.random.default_rng(0),
        iterations=500,
    )
    assert path is not None
    assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
    assert all(segment_free(a, b, wall) for a, b in itertools.pairwise(path))


def test_same_seed_same_path_and_none_when_impossible():
    start, goal = np.array([-1.0, 0.0]), np.array([1.0, 0.0])
    args = (wall, np.full(2, -2.0), np.full(2, 2.0))
    a = plan(start, goal, *args, np.random.default_rng(5), iterations=500)
    b = plan(start, goal, *args, np.random.default_rng(5), iterations=500)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))

    def enclosed(q):
        return abs(q[0]) > 0.5  # the goal lies in a region unreachable from the start

    assert (
        plan(
            np.zeros(2),
            np.array([1.0, 0.0]),
            enclosed,
            np.full(2, -2.0),
            np.full(2, 2.0),
            np.random.default_rng(0),
            iterations=100,
        )
        is None
    )
