"""Compiling to a Hierarchy and evaluating it on grasps, logits and explanations."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import gracelang
from gracelang.context import Context
from gracelang.criteria.registry import Registry
from gracelang.errors import BackendError, GraceSemanticError, GraceSyntaxError
from gracelang.lang.diagnostics import render_all

SOURCE = """
hierarchy demo
criterion high = test.height(height = 10 cm, sharpness = 50)
criterion down = test.upright()
priority 1: down
priority 2: high
"""


def grasps(z: list[float], down: list[bool]) -> torch.Tensor:
    T = torch.eye(4, dtype=torch.float64).repeat(len(z), 1, 1)
    T[:, 2, 3] = torch.tensor(z, dtype=torch.float64)
    flip = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))
    T[torch.tensor(down), :3, :3] = flip
    return T


def test_evaluate_orders_grasps_by_levels(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    assert [level.names for level in h.levels] == [("down",), ("high",)]
    ev = h.evaluate(grasps([0.5, 0.0, 0.5], [True, True, False]), Context())
    u = ev.utility
    assert u[0] > u[1] > u[2]  # down outranks high
    assert ev.level_satisfied.tolist() == [2, 1, 0]
    assert set(ev.probabilities) == {"down", "high"}
    assert torch.allclose(ev.expected_rank, -u)


def test_parameters_arrive_in_si(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    assert h.backends()["high"].settings["height"] == pytest.approx(0.1)
    assert h.backends()["down"].settings["sharpness"] == 5.0  # default filled


def test_utility_is_differentiable_through_the_criteria(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    T = grasps([0.05], [True]).requires_grad_(True)
    h.lower_bound(T, Context()).sum().backward()
    assert T.grad is not None and T.grad[0, 2, 3] > 0  # higher is better for 'high'


def test_evaluate_logits_accepts_numpy_and_checks_shape(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    # columns in criteria order (down, high); the second grasp fails level 1, holds level 2
    ev = h.evaluate_logits(np.array([[np.inf, np.inf], [-np.inf, np.inf]]))
    assert ev.utility.tolist() == [-1.0, -3.0]
    with pytest.raises(ValueError, match=r"shape \(B, 2\)"):
        h.evaluate_logits(np.zeros((3, 5)))


def test_explain_names_every_level(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    text = h.explain(grasps([0.5], [True]), Context())
    assert "level 1 (weight 2)" in text and "p(high)" in text


def test_spec_hash_ignores_layout_and_comments(test_registry: Registry) -> None:
    other = (
        "# same meaning\nhierarchy demo\ncriterion down = test.upright(sharpness = 5)\n"
        "criterion high = test.height(sharpness = 50, height = 0.1 m)\n"
        "priority 2: high\npriority 1: down\n"
    )
    a = gracelang.compile_source(SOURCE, registry=test_registry)
    b = gracelang.compile_source(other, registry=test_registry)
    assert a.spec_hash == b.spec_hash
    swapped = (
        SOURCE.replace("priority 1: down", "priority 9: down")
        .replace("priority 2: high", "priority 1: high")
        .replace("priority 9: down", "priority 2: down")
    )
    assert gracelang.compile_source(swapped, registry=test_registry).spec_hash != a.spec_hash


def test_reordering_priorities_is_an_edit_of_the_priority_lines(test_registry: Registry) -> None:
    swapped = SOURCE.replace(
        "priority 1: down\npriority 2: high", "priority 1: high\npriority 2: down"
    )
    h = gracelang.compile_source(swapped, registry=test_registry)
    ev = h.evaluate(grasps([0.5, 0.0], [False, True]), Context())
    assert ev.utility[0] > ev.utility[1]  # height outranks orientation


def test_errors_raise_with_all_diagnostics(test_registry: Registry) -> None:
    with pytest.raises(GraceSyntaxError) as syntax:
        gracelang.compile_source("criterion a = test.height(\npriority 1 a\n")
    assert len(syntax.value.diagnostics) == 2
    with pytest.raises(GraceSemanticError) as semantic:
        gracelang.compile_source("priority 1: a and b\n", registry=test_registry)
    assert [d.code for d in semantic.value.diagnostics] == ["undeclared-criterion"] * 2
    rendered = render_all(semantic.value.diagnostics, semantic.value.sources)
    assert "<string>:1:13: error: criterion 'a' is not declared" in rendered


def test_backend_returning_nan_is_named_in_the_error(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    T = grasps([float("nan")], [True])
    with pytest.raises(BackendError, match="NaN logits for 'high'"):
        h.utility(T, Context())


def test_compile_file_resolves_use_relative_to_the_file(tmp_path) -> None:
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "base.grace").write_text("criterion s = stability.net()\n")
    (tmp_path / "main.grace").write_text('use "lib/base.grace"\npriority 1: s\n')
    h = gracelang.compile_file(tmp_path / "main.grace")
    assert h.name == "main" and h.criterion_names == ("s",)
