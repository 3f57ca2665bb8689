"""A requirement (`require`) gates execution: only grasps meeting it run, and where only
grasps that break it are feasible the run has no grasp, naming the requirement."""

from __future__ import annotations

import pytest
import torch

from gracelang.artifacts import RunReport
from gracelang.compiler import compile_source
from gracelang.compiler.evaluation import Evaluation
from gracelang.optim.result import OptimizationResult
from gracelang.runner.pipeline import NoGrasp
from gracelang.runner.stages import eligible_grasps, requirement_blocks

RULES = """
criterion clear = collision.boxes()
criterion handover = intention.region(task = "handover")
criterion handle_free = intention.region(task = "handover")
priority 1: clear
priority 2: handover
require handle_free >= 0.9
"""


def _result(final: list[list[float]], initial: list[list[float]]) -> OptimizationResult:
    def evaluation(p: list[list[float]]) -> Evaluation:
        logits = torch.logit(torch.tensor(p, dtype=torch.float64))
        return Evaluation(("clear", "handover"), logits, (0, 1), 2, requirements=("handle_free",))

    grasps = torch.eye(4, dtype=torch.float64).repeat(len(final), 1, 1)
    return OptimizationResult("grace", {}, grasps, evaluation(final), evaluation(initial), ())


def _report() -> RunReport:
    return RunReport(
        rules="r", spec_hash="h", scene="s", target="t", seed=0, method="grace", params={}
    )


@pytest.fixture(scope="module")
def hierarchy():  # type: ignore[no-untyped-def]
    return compile_source(RULES, "r.grace")


def test_only_grasps_that_meet_the_requirement_are_executed(hierarchy) -> None:  # type: ignore[no-untyped-def]
    result = _result([[0.9, 0.9, 0.99], [0.9, 0.9, 0.5], [0.9, 0.2, 0.95]], [[0.9, 0.9, 0.2]])
    assert requirement_blocks(result, hierarchy) is None  # grasp 1 is feasible and meets it
    assert eligible_grasps(result, 10, _report(), 1, hierarchy) == [0, 2]


def test_no_grasp_where_every_feasible_grasp_breaks_the_requirement(hierarchy) -> None:  # type: ignore[no-untyped-def]
    # the grasps that meet it hit something (clear 0.1); the clear ones touch the handle
    result = _result([[0.1, 0.9, 0.99]], [[0.9, 0.9, 0.3], [0.95, 0.2, 0.1]])
    with pytest.raises(NoGrasp, match="no feasible grasp meets the requirement `handle_free`"):
        eligible_grasps(result, 10, _report(), 1, hierarchy)


def test_no_grasp_where_none_meets_the_requirement(hierarchy) -> None:  # type: ignore[no-untyped-def]
    result = _result([[0.1, 0.9, 0.3]], [[0.1, 0.9, 0.3]])
    with pytest.raises(NoGrasp, match="no grasp meets the requirement `handle_free`"):
        eligible_grasps(result, 10, _report())


@pytest.mark.slow
def test_handing_over_scissors_no_executed_grasp_has_a_finger_on_the_handle(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from pathlib import Path

    import numpy as np

    from gracelang.criteria.intention.contact import grasped_part_counts
    from gracelang.runner import RunRequest, run_job

    root = Path(__file__).parents[2]
    request = RunRequest(
        rules=root / "rules/handover_safe.grace", scene="diner_free",
        say="hand me the scissors", out=tmp_path / "run", render=False,
    )  # fmt: skip
    outcome = run_job(request)
    assert outcome.report.executed and outcome.result is not None
    assert outcome.perceived is not None and outcome.perceived.context.object is not None
    cloud = outcome.perceived.context.object
    executed = [g.rank - 1 for g in outcome.report.executed]
    counts = grasped_part_counts(outcome.result.grasps[executed], cloud)  # (K, parts)
    assert np.all(counts[:, list(cloud.part_names).index("handle")] == 0)


@pytest.mark.slow
def test_a_knife_whose_only_feasible_grasps_are_on_the_handle_is_no_grasp(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from pathlib import Path

    from gracelang.runner import RunRequest, run_job

    root = Path(__file__).parents[2]
    request = RunRequest(
        rules=root / "rules/handover_safe.grace", scene="bowl_knife",
        say="hand me the knife", out=tmp_path / "run", render=False,
    )  # fmt: skip
    report = run_job(request).report
    assert report.outcome == "no_grasp" and report.executed == []
    assert "requirement `handle_free`" in (report.no_grasp_reason or "")
