"""bench_agreement's classification of execution outcomes and its tally, on synthetic records."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from bench_agreement import AGREE, DISAGREE, EXCLUDED, Record, classify, expand, tally


@pytest.mark.parametrize(
    "detail",
    [
        "lifted and held: moved 12.0 cm (lift 3.0 cm + retreat 12.0 cm)",
    ],
)
def test_success_agrees(detail: str) -> None:
    assert classify("success", detail)[0] == AGREE


@pytest.mark.parametrize(
    "detail",
    [
        "dropped: the object is not between the fingers after the extraction; moved 0.2 cm (x)",
        "the object rose only 1.0 cm during a 15 cm lift; moved 1.0 cm (lift 15.0 cm)",
        "the object still touches shelf after lift 3.0 cm; moved 3.0 cm (lift 3.0 cm)",
        "the object moved only 2.0 cm during retreat 12.0 cm; moved 2.0 cm (retreat 12.0 cm)",
    ],
)
def test_failures_after_closing_are_grasp_quality(detail: str) -> None:
    """The arm got there without a collision: a failure of the grasp, counted as agreeing."""
    verdict, cause = classify("grasp_failure", detail)
    assert verdict == AGREE and "quality" in cause


@pytest.mark.parametrize(
    ("category", "detail", "words"),
    [
        ("robot_error", "no collision-free motion to the pre-grasp", "no path"),
        ("robot_error", "home collides with shelf (panda_link3): no motion", "home"),
        ("robot_error", "no IK solution for the pre-grasp", "no IK for the pre-grasp"),
        ("robot_error", "no IK solution along the approach", "no IK along the approach"),
        ("robot_error", "no IK solution for the lift", "no extraction"),
        ("robot_error", "no room to take the object away: lift 1.0 cm of 15 cm", "no extraction"),
        ("disturbed", "on the way in: knocked bowl (2.1 cm, 3°)", "knocked"),
    ],
)
def test_motion_failures_disagree(category: str, detail: str, words: str) -> None:
    verdict, cause = classify(category, detail)
    assert verdict == DISAGREE
    assert cause.startswith(category) and words in cause


@pytest.mark.parametrize(
    ("detail", "part"),
    [
        ("collision at the pre-grasp with shelf (panda_hand, panda_leftfinger)", "hand"),
        ("collision at the pre-grasp with shelf (panda_link6, panda_hand)", "arm"),
        ("collision on the approach with bowl, table (panda_rightfinger)", "hand"),
        ("collision on the approach with itself (panda_link1, panda_link7)", "arm"),
    ],
)
def test_collisions_disagree_by_part(detail: str, part: str) -> None:
    verdict, cause = classify("grasp_failure", detail)
    where = "at the pre-grasp" if "pre-grasp" in detail else "on the approach"
    assert verdict == DISAGREE
    assert cause == f"grasp_failure: collision {where} ({part})"


@pytest.mark.parametrize("category", ["sim_error", "no_grasp", "planned"])
def test_what_is_not_a_motion_case(category: str) -> None:
    assert classify(category, "PyBullet failed: x")[0] == EXCLUDED


def test_tally_counts_feasible_grasps_only() -> None:
    met = {"stable": 0.9, "path": 0.7}
    records = [
        Record("a", 1, "success", "lifted and held", met),
        Record("a", 2, "grasp_failure", "dropped: the object is not between the fingers", met),
        Record("a", 3, "robot_error", "no collision-free motion to the pre-grasp", met),
        Record("a", 4, "sim_error", "PyBullet failed", met),
        Record("b", 1, "robot_error", "no collision-free motion to the pre-grasp",
               {"stable": 0.9, "path": 0.4}),
        Record("b", 2, "success", "lifted and held", {"stable": 0.5, "path": 0.9}),
    ]  # fmt: skip
    assert [r.feasible for r in records] == [True] * 4 + [False] * 2
    t = tally(records)
    assert (t.feasible, t.agree, t.disagree, t.excluded) == (4, 2, 1, 1)
    assert t.causes == {"robot_error: no path to the pre-grasp": 1}
    assert t.share == pytest.approx(2 / 3)
    assert math.isnan(tally(records[4:]).share)


def test_expand_seed_ranges() -> None:
    assert expand(["shelf", "gen-box:7-9", "gen-table:3"]) == [
        "shelf", "gen-box:7", "gen-box:8", "gen-box:9", "gen-table:3",
    ]  # fmt: skip
