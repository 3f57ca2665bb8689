"""On conflict_plan, execution.plan above execution.reach chooses grasps the arm can get to."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from plan_conflict import plan_conflict

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_plan_grace_chooses_other_grasps_with_a_path_on_conflict_plan() -> None:
    result = plan_conflict(
        "conflict_plan", (ROOT / "rules/sec.grace", ROOT / "rules/plan.grace"), seed=0, top=10
    )
    sec, plan = result.sides
    assert len(sec.p_path) == len(plan.p_path) == 10
    # sec.grace's best grasps: execution.plan sees no way to most of them, nor does the planner
    assert sec.p_path[0] < 0.5
    assert np.median(sec.p_path) < 0.5
    assert sum(sec.found) <= len(sec.found) // 2
    # plan.grace's: a way to most, by the criterion and by the planner, at the same configuration
    assert np.median(plan.p_path) > 0.5
    assert plan.reported is not None and min(plan.reported) > 0.5
    assert sum(plan.found) > sum(sec.found)
    assert sum(plan.found) > len(plan.found) // 2
    # and they are other grasps, not sec.grace's moved a little
    assert result.moved_mm > 50 or result.moved_deg > 30
