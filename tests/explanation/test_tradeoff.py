"""Which higher criterion blocks a level the best grasp gives up, from evaluations alone."""

from __future__ import annotations

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.explanation.tradeoff import tradeoffs
from gracelang.optim.result import OptimizationResult

CRITERIA = ("stable", "reachable", "clear")


def _evaluation(p: list[list[float]]) -> Evaluation:
    probabilities = torch.tensor(p, dtype=torch.float64)
    return Evaluation(CRITERIA, torch.logit(probabilities), (0, 1, 2), 3)


def _result(final: list[list[float]], initial: list[list[float]]) -> OptimizationResult:
    grasps = torch.eye(4, dtype=torch.float64).expand(len(final), 4, 4)
    return OptimizationResult("grace", {}, grasps, _evaluation(final), _evaluation(initial), ())


def test_names_the_higher_criterion_that_no_grasp_meeting_the_level_keeps() -> None:
    result = _result(
        final=[[0.9, 0.95, 0.1], [0.9, 0.9, 0.2]],  # best: stable, reachable; not clear
        initial=[[0.8, 0.41, 0.9], [0.7, 0.2, 0.8], [0.9, 0.9, 0.3]],  # clear ones unreachable
    )
    (found,) = tradeoffs(result)
    assert found.level == 3 and found.names == ("clear",)
    text = str(found)
    assert text.startswith("level 3 (clear) given up: among the 2 evaluated grasps")
    assert "none keeps `reachable` (best p 0.41)" in text


def test_a_level_no_grasp_meets_and_a_best_grasp_that_keeps_everything() -> None:
    none_clear = _result([[0.9, 0.9, 0.1]], [[0.9, 0.9, 0.3]])
    (found,) = tradeoffs(none_clear)
    assert "no evaluated grasp satisfies it (best P 0.30)" in str(found)
    assert tradeoffs(_result([[0.9, 0.9, 0.9]], [[0.5, 0.1, 0.1]])) == []


def test_criteria_that_hold_apart_but_never_together() -> None:
    # level 3 is met by grasps that keep stable or reachable, but never both
    result = _result([[0.9, 0.9, 0.1]], [[0.9, 0.2, 0.9], [0.2, 0.9, 0.9], [0.3, 0.8, 0.7]])
    (found,) = tradeoffs(result)
    assert "none keeps every level above together" in str(found)
    assert "`stable` fails on 2" in str(found) and "`reachable` fails on 1" in str(found)


def test_the_run_summary_names_what_blocked_a_level() -> None:
    from gracelang.artifacts import RunReport
    from gracelang.explanation.summary import summary_table

    result = _result([[0.9, 0.95, 0.1]], [[0.8, 0.2, 0.9]])
    text = summary_table(
        RunReport(
            rules="r.grace",
            spec_hash="h",
            scene="shelf",
            target="mug",
            seed=0,
            method="grace",
            params={},
        ),
        result,
    )
    assert "trade-off: level 3 (clear) given up: one grasp satisfies it, but does not keep" in text
    assert "does not keep `reachable` (best p 0.20)" in text


def test_a_level_given_up_for_a_requirement_names_it() -> None:
    """The clear grasps keep every level above but touch the handle: the requirement blocks."""
    names = ("stable", "clear", "handle_free")
    final = torch.logit(torch.tensor([[0.9, 0.1, 0.99]], dtype=torch.float64))
    initial = torch.logit(torch.tensor([[0.9, 0.9, 0.2]], dtype=torch.float64))
    evaluation = Evaluation(names[:2], final, (0, 1), 2, requirements=names[2:])
    result = OptimizationResult(
        "grace", {}, torch.eye(4, dtype=torch.float64)[None], evaluation,
        evaluation.with_logits(initial), (),
    )  # fmt: skip
    (found,) = tradeoffs(result)
    assert "those that keep every level above break the requirement `handle_free`" in str(found)
