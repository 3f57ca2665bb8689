"""The OMPL joint-space planner on a toy 2-D problem, and the arm's self-collision pairs."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gracelang.sim.motion.joint_planner import PLANNERS, plan, segment_free
from gracelang.sim.motion.selfcollision import disabled_pairs, find_panda_srdf

LOWER, UPPER = np.full(2, -2.0), np.full(2, 2.0)
START, GOAL = np.array([-1.0, 0.0]), np.array([1.0, 0.0])


def wall(q: np.ndarray) -> bool:
    """Free unless inside a wall at |x| < 0.2 spanning y in [-1, 0.8]."""
    return not (abs(q[0]) < 0.2 and -1.0 <= q[1] <= 0.8)


def test_straight_line_when_free():
    path = plan(np.array([-1.0, 1.0]), np.array([1.0, 1.0]), wall, LOWER, UPPER, seed=0)
    assert len(path) == 2


@pytest.mark.parametrize("name", ["RRTConnect", "RRT", "BITstar", "KPIECE1"])
def test_plans_around_an_obstacle_and_every_segment_is_free(name):
    assert not segment_free(START, GOAL, wall)
    path = plan(START, GOAL, wall, LOWER, UPPER, seed=0, planner=name)
    assert path is not None
    assert np.array_equal(path[0], START) and np.array_equal(path[-1], GOAL)
    assert all(segment_free(a, b, wall, step=0.005) for a, b in itertools.pairwise(path))


def test_the_path_is_shortened():
    path = plan(START, GOAL, wall, LOWER, UPPER, seed=0)
    length = sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(path))
    assert length < 4.0  # around the wall's top end (≈ 2.7) or bottom (≈ 2.9), not a random walk


def test_same_seed_same_path_after_other_plans():
    first = plan(START, GOAL, wall, LOWER, UPPER, seed=5)
    plan(START, GOAL, wall, LOWER, UPPER, seed=6)
    again = plan(START, GOAL, wall, LOWER, UPPER, seed=5)
    assert len(first) == len(again)
    assert all(np.array_equal(x, y) for x, y in zip(first, again, strict=True))


def test_none_when_impossible_and_unknown_planners_are_refused():
    def enclosed(q):
        return abs(q[0]) < 0.5 or abs(q[0]) > 0.9  # the goal lies in a band apart from the start

    def goal_blocked(q):
        return abs(q[0]) < 0.5

    goal = np.array([1.0, 0.0])
    assert plan(np.zeros(2), goal, enclosed, LOWER, UPPER, 0, checks=500) is None
    assert plan(np.zeros(2), goal, goal_blocked, LOWER, UPPER, 0) is None
    with pytest.raises(ValueError, match="RRTConnect"):
        plan(START, GOAL, wall, LOWER, UPPER, seed=0, planner="PRM")
    assert "PRM" not in PLANNERS


def test_the_panda_srdf_disables_adjacent_links():
    srdf = find_panda_srdf()
    assert srdf is not None
    pairs = disabled_pairs(srdf)
    assert frozenset(("panda_link3", "panda_link4")) in pairs
    assert frozenset(("panda_link1", "panda_hand")) not in pairs
