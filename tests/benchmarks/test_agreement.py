"""bench_agreement's classification of execution outcomes and its tally, on synthetic records."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from bench_agreement import (
    AGREE,
    DISAGREE,
    EXCLUDED,
    HAND_ON_APPROACH,
    QUALITY,
    Record,
    classify,
    tally,
)

from gracelang.experiments.trial import GraspRecord

MET = {"stable": 0.9, "path": 0.7}


def grasp(category: str, detail: str = "", p: dict | None = None) -> GraspRecord:
    executed = category != "no_grasp"
    success = category == "success"
    return GraspRecord(1, -1.0, dict(p or MET), 2, executed, success, category, detail, 0.1, [])


def test_success_agrees() -> None:
    assert classify(grasp("success", "lifted and held: moved 12.0 cm")) == (AGREE, "success")


@pytest.mark.parametrize(
    "detail",
    [
        "dropped: the object is not between the fingers after the extraction; moved 0.2 cm",
        "the object rose only 1.0 cm during a 15 cm lift; moved 1.0 cm (lift 15.0 cm)",
        "the object still touches shelf after lift 3.0 cm; moved 3.0 cm (lift 3.0 cm)",
        "the object moved only 2.0 cm during retreat 12.0 cm; moved 2.0 cm (retreat 12.0 cm)",
    ],
)
def test_failures_after_closing_are_the_grasps_quality(detail: str) -> None:
    """The arm got there without a collision: a failure of the grasp, counted as agreeing."""
    assert classify(grasp("grasp_failure", detail)) == (AGREE, QUALITY)


@pytest.mark.parametrize(
    ("category", "detail", "kind"),
    [
        ("robot_error", "no collision-free motion to the pre-grasp", "no free motion"),
        ("robot_error", "home collides with shelf (panda_link3): no motion", "other robot error"),
        ("robot_error", "no IK solution for the pre-grasp", "no IK"),
        ("robot_error", "no IK solution along the approach", "no IK"),
        ("robot_error", "no IK solution for the lift", "no IK"),
        ("robot_error", "no room to take the object away: lift 1.0 cm of 15 cm", "other robot"),
        ("grasp_failure", "collision at the pre-grasp with shelf (panda_hand)", "pre-grasp"),
        ("grasp_failure", "collision at the pre-grasp with shelf (panda_link6)", "pre-grasp"),
        ("grasp_failure", "collision on the approach with bowl (panda_link7, panda_hand)", "arm"),
        ("disturbed", "on the way in: knocked bowl (2.1 cm, 3°)", "knocked"),
    ],
)
def test_motion_failures_disagree(category: str, detail: str, kind: str) -> None:
    verdict, cause = classify(grasp(category, detail))
    assert verdict == DISAGREE
    assert cause.startswith(f"{category}: ") and kind in cause


@pytest.mark.parametrize(
    "detail",
    [
        "collision on the approach with shelf (panda_hand, panda_leftfinger)",
        "collision on the approach with bowl, table (panda_rightfinger)",
    ],
)
def test_the_hand_alone_on_the_approach_is_not_the_arms(detail: str) -> None:
    """The path was planned and the arm went in clear: the hand's approach, listed beside."""
    assert classify(grasp("grasp_failure", detail)) == (AGREE, HAND_ON_APPROACH)


@pytest.mark.parametrize("category", ["sim_error", "no_grasp"])
def test_what_is_not_a_motion_case(category: str) -> None:
    assert classify(grasp(category, "PyBullet failed: x"))[0] == EXCLUDED


def test_tally_counts_feasible_grasps_only() -> None:
    unsure = {"stable": 0.9, "path": 0.4}
    at_threshold = {"stable": 0.5, "path": 0.9}
    records = [
        Record("a", grasp("success", "lifted and held")),
        Record("a", grasp("grasp_failure", "dropped: the object is not between the fingers")),
        Record("a", grasp("robot_error", "no collision-free motion to the pre-grasp")),
        Record("a", grasp("sim_error", "PyBullet failed")),
        Record("b", grasp("robot_error", "no collision-free motion to the pre-grasp", unsure)),
        Record("b", grasp("success", "lifted and held", at_threshold)),
    ]
    assert [r.feasible for r in records] == [True] * 4 + [False] * 2
    t = tally(records)
    assert (t.feasible, t.agree, t.disagree, t.excluded) == (4, 2, 1, 1)
    assert t.causes == {"robot_error: no free motion": 1}
    assert t.share == pytest.approx(2 / 3)
    assert math.isnan(tally(records[4:]).share)
