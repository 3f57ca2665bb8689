"""Specialization: a conditional hierarchy in one situation is the file one would write for it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

import gracelang
from gracelang.compiler import analyze_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.compiler.ir import EmptySpecialization, SpecializationNeeded
from gracelang.context import Context
from gracelang.criteria.registry import Registry
from gracelang.lang.conditions import Situation

RULES = Path(__file__).parents[2] / "rules"

SOURCE = """
criterion down = test.upright()
criterion high = test.height(height = 10 cm, sharpness = 50)
criterion low = test.height(height = 50 cm, sharpness = 50) when kind = "mug"
priority 1: down
priority 2: high when task = "handover"
priority 2: low when task = "use"
"""


def spec_of(name: str):
    return analyze_file(RULES / name).raise_for_errors()


@pytest.mark.parametrize("task, plain", [("handover", "handover.grace"), ("use", "use.grace")])
def test_tasks_grace_is_handover_and_use_grace_in_their_tasks(task: str, plain: str) -> None:
    tasks, reference = spec_of("tasks.grace"), spec_of(plain)
    special = tasks.specialize(Situation(task, "knife", frozenset({"handle", "blade"})))
    assert special.canonical() == reference.canonical()
    assert special.spec_hash == reference.spec_hash
    assert [level.names for level in special.levels] == [lv.names for lv in reference.levels]
    assert special.thresholds == reference.thresholds and not special.conditional
    gen = torch.Generator().manual_seed(1)
    logits = torch.randn(500, len(special.columns), generator=gen, dtype=torch.float64) * 6
    a = Hierarchy(special).evaluate_logits(logits)
    b = Hierarchy(reference).evaluate_logits(logits)
    assert torch.equal(a.utility, b.utility) and torch.equal(a.lower_bound, b.lower_bound)
    assert torch.equal(a.level_satisfied, b.level_satisfied)


def test_without_a_matching_task_the_task_level_is_left_out() -> None:
    special = spec_of("tasks.grace").specialize(Situation("hold"))
    assert [level.names for level in special.levels] == [
        ("stable",),
        ("reachable", "clear", "arm_clear"),
    ]
    assert special.specialize(Situation()) is special  # nothing conditional is left


def test_levels_and_criteria_fall_away_and_the_rest_is_renumbered(
    test_registry: Registry,
) -> None:
    spec = gracelang.compile_source(SOURCE, registry=test_registry).spec
    use_mug = spec.specialize(Situation("use", "mug"))
    assert [(lv.index, lv.names) for lv in use_mug.levels] == [(1, ("down",)), (2, ("low",))]
    use_knife = spec.specialize(Situation("use", "knife"))  # `low` is for mugs: level 2 empties
    assert [(lv.index, lv.names) for lv in use_knife.levels] == [(1, ("down",))]
    assert use_knife.situation == Situation("use", "knife")


def test_hierarchy_specializes_once_per_situation_and_shares_backends(
    test_registry: Registry,
) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    handover = h.specialize(Context(task="handover"))
    assert handover is h.specialize(Situation("handover"))
    assert handover.criterion_names == ("down", "high")
    use = h.specialize(Situation("use", "mug"))
    assert use.backends()["down"] is handover.backends()["down"]
    plain = gracelang.compile_source(
        "criterion d = test.upright()\npriority 1: d\n", registry=test_registry
    )
    assert plain.specialize(Context(task="use")) is plain


def test_evaluating_in_a_context_uses_its_situation(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    T = torch.eye(4, dtype=torch.float64).repeat(2, 1, 1)
    T[:, 2, 3] = torch.tensor([0.3, 0.05])
    T[:, :3, :3] = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))
    ev = h.evaluate(T, Context(task="handover"))
    assert ev.criteria == ("down", "high") and ev.level_satisfied.tolist() == [2, 1]
    mug = Context.from_arrays(np.zeros((3, 3)), object_kind="mug", task="use")
    assert h.evaluate(T, mug).criteria == ("down", "low")
    with pytest.raises(SpecializationNeeded, match="specialize"):
        h.evaluate_logits(torch.zeros((1, 2)))


def test_a_situation_where_no_priority_applies_is_an_error(test_registry: Registry) -> None:
    text = 'criterion d = test.upright()\npriority 1: d when task = "use"\n'
    h = gracelang.compile_source(text, registry=test_registry)
    with pytest.raises(EmptySpecialization, match=r'no priority .* applies with task "hold"'):
        h.specialize(Context(task="hold"))


def test_situation_of_a_context_reads_task_kind_and_parts() -> None:
    context = Context.from_arrays(
        np.zeros((2, 3)),
        part_labels=[0, 1],
        part_names=("handle", "blade"),
        object_kind="knife",
        task="handover",
    )
    assert Situation.of(context) == Situation("handover", "knife", frozenset({"handle", "blade"}))
    assert Situation.of(Context()) == Situation()
