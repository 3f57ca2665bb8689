"""Requirements: evaluated after the ranked criteria, kept out of the levels, and below every
grasp that meets them when they fail (the laws: tests/compiler/test_utility_laws.py)."""

from __future__ import annotations

import pytest
import torch

import gracelang
from gracelang.context import Context
from gracelang.criteria.registry import Registry

SOURCE = """
criterion down = test.upright()
criterion high = test.height(height = 10 cm, sharpness = 50)
criterion tall = test.height(height = 20 cm, sharpness = 50)
priority 1: down
priority 2: high
require tall >= 0.9
"""


def grasps(z: list[float], down: list[bool]) -> torch.Tensor:
    T = torch.eye(4, dtype=torch.float64).repeat(len(z), 1, 1)
    T[:, 2, 3] = torch.tensor(z, dtype=torch.float64)
    flip = torch.diag(torch.tensor([1.0, -1.0, -1.0], dtype=torch.float64))
    T[torch.tensor(down), :3, :3] = flip
    return T


def test_requirements_are_columns_after_the_criteria(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    assert h.criterion_names == ("down", "high") and h.spec.requirement_names == ("tall",)
    assert list(h.backends()) == ["down", "high", "tall"]
    assert h.spec.thresholds == (0.5, 0.5, 0.9)
    ev = h.evaluate(grasps([0.5, 0.21, 0.15], [True, True, True]), Context())
    assert ev.logits.shape == (3, 3) and ev.probability_matrix.shape == (3, 2)
    assert ev.requirements == ("tall",) and set(ev.probabilities) == {"down", "high"}
    # tall: p = σ(50 (z - 0.2)): 1.0, 0.62 (< 0.9), 0.08
    assert ev.requirement_met[:, 0].tolist() == [True, False, False]
    assert ev.requirements_met.tolist() == [True, False, False]
    assert ev.unmet_requirements(1) == ("tall",) and ev.unmet_requirements(0) == ()
    assert ev.level_satisfied.tolist() == [2, 2, 2]  # levels only
    assert ev.utility[0] > -(2.0**2) > ev.utility[1] > ev.utility[2]
    assert set(ev.requirement_probabilities) == {"tall"}
    assert ev.raw_requirement_matrix[1, 0].item() == pytest.approx(
        torch.sigmoid(torch.tensor(0.5)).item()
    )


def test_gradient_steps_are_pulled_towards_meeting_a_requirement(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    T = grasps([0.15], [True]).requires_grad_(True)
    ev = h.evaluate(T, Context())
    (ev.lower_bound.sum() + ev.utility.sum()).backward()
    assert T.grad is not None and torch.isfinite(T.grad).all() and T.grad[0, 2, 3] > 0


def test_evaluate_logits_checks_the_columns_and_with_logits_keeps_them(
    test_registry: Registry,
) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    with pytest.raises(ValueError, match=r"shape \(B, 3\).*requirements \('tall',\)"):
        h.evaluate_logits(torch.zeros((2, 2)))
    ev = h.evaluate_logits(torch.zeros((2, 3)))
    again = ev.with_logits(torch.full((4, 3), 9.0, dtype=torch.float64))
    assert again.requirements == ("tall",) and again.requirements_met.all()
    with pytest.raises(ValueError, match="with_logits"):
        type(ev)(ev.criteria, torch.zeros((2, 2)), ev.level_of, ev.n_levels, requirements=("tall",))


def test_explain_of_a_grasp_names_the_requirement_it_fails(test_registry: Registry) -> None:
    h = gracelang.compile_source(SOURCE, registry=test_registry)
    text = h.explain(grasps([0.21], [True]), Context())
    assert "requirements: fails tall" in text and "vs θ 0.9" in text
