"""The extraction planner on a fake `reach`: straight up in free space, up then back out under a
board, nothing where everything is blocked, and the fixed straight lift of `lift`."""

from __future__ import annotations

import numpy as np
import pytest

from gracelang.sim import extraction
from gracelang.sim.extraction import CLEARANCE, DISTANCE, PROBE_STEP

APPROACH_X = np.array([1.0, 0.0, 0.0])  # a side grasp: the hand came in along world +x
TOP_DOWN = np.array([0.0, 0.0, -1.0])


def reach_below(ceiling: float, calls: list | None = None):
    """A fake ReachFn: free wherever the hand's offset stays below `ceiling` [m]; the 'joint
    angles' are the offset itself, so the chain of previous solutions can be checked."""

    def reach(offset: np.ndarray, q_previous: np.ndarray) -> np.ndarray | None:
        if calls is not None:
            calls.append((offset.copy(), q_previous.copy()))
        return offset.copy() if offset[2] < ceiling + 1e-9 else None

    return reach


def test_free_space_lifts_the_whole_distance_straight_up():
    motion = extraction.plan("extract", APPROACH_X, np.zeros(3), reach_below(1.0))
    assert motion.lift == pytest.approx(DISTANCE) and motion.retreat == 0.0
    assert motion.offsets[-1] == pytest.approx([0, 0, DISTANCE])
    assert len(motion.qs) == len(motion.offsets) == round(DISTANCE / PROBE_STEP)
    assert motion.describe() == "lift 15.0 cm"


def test_under_a_board_it_lifts_short_of_it_then_retreats_along_the_approach():
    ceiling = 0.045  # the first blocked probe is at 5 cm
    motion = extraction.plan("extract", APPROACH_X, np.zeros(3), reach_below(ceiling))
    assert motion.lift == pytest.approx(0.04 - CLEARANCE)
    assert motion.distance == pytest.approx(DISTANCE)
    top = motion.offsets[round(motion.lift / PROBE_STEP) - 1]
    assert top == pytest.approx([0, 0, motion.lift])
    # the rest goes back out, along -x, at the lifted height
    assert motion.offsets[-1] == pytest.approx([-motion.retreat, 0, motion.lift])
    assert np.all(motion.offsets[:, 2] <= ceiling)
    assert motion.describe() == "lift 3.0 cm + retreat 12.0 cm"
    assert motion.displacement == pytest.approx(np.hypot(0.03, 0.12))


def test_a_retreat_never_goes_down_into_the_support():
    tilted = np.array([0.8, 0.0, 0.6])  # the hand came in rising: -z points down
    motion = extraction.plan("extract", tilted, np.zeros(3), reach_below(0.0))
    assert motion.lift == 0.0 and motion.retreat == pytest.approx(DISTANCE)
    assert motion.offsets[:, 2] == pytest.approx(0.0)
    assert motion.offsets[-1] == pytest.approx([-DISTANCE, 0, 0])
    straight_up = np.array([0.0, 0.0, 1.0])  # from below: no way back but down
    assert extraction.plan("extract", straight_up, np.zeros(3), reach_below(0.0)).distance == 0


def test_each_waypoint_is_solved_from_the_previous_one():
    calls: list = []
    q_grasp = np.array([9.0, 9.0, 9.0])
    extraction.plan("extract", APPROACH_X, q_grasp, reach_below(0.025, calls))
    assert calls[0][1] == pytest.approx(q_grasp)
    for (_, q_previous), (offset, _) in zip(calls[1:], calls[:-1], strict=True):
        if offset[2] < 0.025:  # solved: the next one starts from it
            assert q_previous == pytest.approx(offset)


def test_blocked_everywhere_plans_no_distance():
    motion = extraction.plan("extract", TOP_DOWN, np.zeros(3), reach_below(-1.0))
    assert motion.distance == 0.0 and len(motion.qs) == 0
    # a top-down grasp retreats upwards too, so a board above it blocks both
    motion = extraction.plan("extract", TOP_DOWN, np.zeros(3), reach_below(0.035))
    assert motion.lift + motion.retreat < DISTANCE / 2


def test_the_old_lift_is_straight_up_and_needs_every_waypoint():
    motion = extraction.plan("lift", APPROACH_X, np.zeros(3), reach_below(1.0))
    assert (motion.lift, motion.retreat) == (DISTANCE, 0.0)
    assert motion.offsets[:, 2] == pytest.approx(np.linspace(0, DISTANCE, 6)[1:])
    assert extraction.plan("lift", APPROACH_X, np.zeros(3), reach_below(0.1)) is None


def test_an_unknown_mode_is_refused():
    with pytest.raises(ValueError, match="extract, lift"):
        extraction.plan("yank", APPROACH_X, np.zeros(3), reach_below(1.0))


def test_a_hand_that_came_down_under_a_board_retreats_towards_the_robot():
    ceiling = 0.035  # room for a 2 cm lift; back along -z is straight up, blocked
    toward_robot = np.array([-0.6, 0.0, -0.3])  # the base: behind and below the grasp
    motion = extraction.plan(
        "extract", TOP_DOWN, np.zeros(3), reach_below(ceiling), toward_robot=toward_robot
    )
    assert motion.lift == pytest.approx(0.02) and motion.distance == pytest.approx(DISTANCE)
    assert motion.offsets[-1] == pytest.approx([-motion.retreat, 0, motion.lift])  # levelled
    without = extraction.plan("extract", TOP_DOWN, np.zeros(3), reach_below(ceiling))
    assert without.distance == pytest.approx(0.02)
