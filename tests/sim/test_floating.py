"""Floating-hand stability labels: held, dropped and colliding grasps, deterministic per grasp."""

from __future__ import annotations

import numpy as np
import pytest

from gracelang.sim import GRASP_FAILURE, SUCCESS, FloatingHand, floating_hand_trial
from gracelang.sim.handgrasps import grasp_in_object


@pytest.fixture(scope="module")
def can_lab():
    with FloatingHand("can") as lab:
        yield lab


def test_grasp_across_a_can_holds_through_the_shake(can_lab):
    outcome = can_lab.trial(grasp_in_object((0, 0, 0.09), (0, 0, -1), (1, 0, 0)))
    assert outcome.success and outcome.category == SUCCESS, outcome.detail


def test_grasp_beside_the_can_drops(can_lab):
    outcome = can_lab.trial(grasp_in_object((0.15, 0, 0.09), (0, 0, -1), (1, 0, 0)))
    assert outcome.category == GRASP_FAILURE and "dropped" in outcome.detail


def test_palm_into_the_can_is_a_collision(can_lab):
    outcome = can_lab.trial(grasp_in_object((0, 0, 0.04), (0, 0, -1), (1, 0, 0)))
    assert outcome.category == GRASP_FAILURE and "collision" in outcome.detail


def test_side_grasp_and_batches_are_deterministic(can_lab):
    side = grasp_in_object((0, 0, 0.06), (1, 0, 0), (0, 1, 0))
    outcomes = can_lab.trials(np.stack([side, side, side]))
    assert all(o.success for o in outcomes), outcomes[0].detail
    assert len({(o.category, o.detail) for o in outcomes}) == 1


def test_one_shot_helper_on_a_mug_handle():
    # the mug's handle loop is on +x; pinch its outer bar across its 14 mm width
    outcome = floating_hand_trial("mug", grasp_in_object((0.045, 0, 0.0475), (-1, 0, 0), (0, 1, 0)))
    assert outcome.success, outcome.detail
