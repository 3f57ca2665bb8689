"""Thresholds: a criterion is met exactly when p > θ (p' = σ(z − logit θ) > 1/2); they decide
which levels hold and never enter U or L; at θ = 1/2 everything is what it is without
thresholds, bit for bit."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from gracelang.compiler import analyze_file, analyze_source
from gracelang.compiler import utility as maths
from gracelang.compiler.evaluation import Evaluation
from gracelang.compiler.hierarchy import Hierarchy

ROOT = Path(__file__).parents[2]
SHIPPED = sorted(p for p in (ROOT / "rules").glob("*.grace"))

SOURCE = """
criterion stable = stability.net()
criterion reachable = execution.reach()
criterion clear = collision.boxes(){clear}
priority 1: stable
priority 2: reachable and clear{level}
"""


def hierarchy(clear: str = "", level: str = "") -> Hierarchy:
    spec = analyze_source(SOURCE.format(clear=clear, level=level)).raise_for_errors()
    return Hierarchy(spec)


def logits_of(p: list[list[float]]) -> torch.Tensor:
    return torch.logit(torch.tensor(p, dtype=torch.float64))


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_rules_evaluate_bit_for_bit_as_the_plain_utility(path: Path) -> None:
    spec = analyze_file(path).raise_for_errors()
    h = Hierarchy(spec)
    if spec.conditional:
        pytest.skip("conditional: tests/compiler/test_specialize.py")
    gen = torch.Generator().manual_seed(0)
    logits = torch.randn(257, len(spec.columns), generator=gen, dtype=torch.float64) * 8
    logits[:5] = torch.tensor([math.inf, -math.inf, 0.0, 1e300, -1e-300])[:, None]
    ev = h.evaluate_logits(logits)
    if spec.requirements:
        return  # a requirement is a change of meaning: tests/compiler/test_requirements.py
    level_of = torch.tensor(spec.level_of)
    assert torch.equal(ev.utility, maths.utility(logits, level_of, spec.n_levels))
    assert torch.equal(ev.lower_bound, maths.lower_bound(logits, level_of, spec.n_levels))
    assert torch.equal(ev.probability_matrix, torch.sigmoid(logits))
    explicit = Evaluation(
        ev.criteria, logits, ev.level_of, ev.n_levels, thresholds=(0.5,) * logits.shape[1]
    )
    assert torch.equal(explicit.utility, ev.utility)
    assert torch.equal(explicit.lower_bound, ev.lower_bound)


@settings(max_examples=300, deadline=None)
@given(st.floats(1e-6, 1 - 1e-6), st.floats(1e-6, 1 - 1e-6))
def test_met_exactly_above_the_threshold(p: float, theta: float) -> None:
    z = torch.logit(torch.tensor([[0.9, 0.9, p]], dtype=torch.float64))
    ev = Evaluation(("s", "r", "c"), z, (0, 1, 1), 2, thresholds=(0.5, 0.5, theta))
    shift = math.log(theta) - math.log1p(-theta)
    assert ev.margins[0, 2].item() == pytest.approx(z[0, 2].item() - shift, abs=1e-12)
    if abs(p - theta) > 1e-9:
        assert bool(ev.probability_matrix[0, 2] > 0.5) == (p > theta)
    assert ev.raw_probability_matrix[0, 2].item() == pytest.approx(p, rel=1e-12)


def test_a_threshold_in_the_level_or_the_declaration_is_the_same() -> None:
    z = logits_of([[0.99, 0.99, 0.93], [0.99, 0.99, 0.97]])
    in_level = hierarchy(level=" >= 0.95").evaluate_logits(z)
    declared = hierarchy(clear=" >= 0.95").evaluate_logits(z)
    assert torch.equal(in_level.utility, declared.utility)
    assert in_level.level_satisfied.tolist() == [1, 2]
    overridden = hierarchy(clear=" >= 0.8", level=" >= 0.95").evaluate_logits(z)
    assert torch.equal(overridden.utility, in_level.utility)  # the use's threshold wins


def test_raising_clear_to_095_changes_which_grasps_satisfy_level_2() -> None:
    z = logits_of(
        [
            [0.99, 0.99, 0.99],  # holds both levels either way
            [0.99, 0.99, 0.90],  # level 2 holds at 0.5, not at 0.95
            [0.99, 0.10, 0.99],  # fails level 2 either way
            [0.10, 0.99, 0.99],  # fails level 1 either way
        ]
    )
    plain, strict = hierarchy().evaluate_logits(z), hierarchy(level=" >= 0.95").evaluate_logits(z)
    assert plain.level_satisfied.tolist() == [2, 2, 1, 0]
    assert strict.level_satisfied.tolist() == [2, 1, 1, 0]
    assert strict.rank.tolist() == [1.0, 2.0, 2.0, 3.0]
    assert torch.equal(strict.level_probabilities[:, 0], plain.level_probabilities[:, 0])
    assert torch.equal(strict.utility, plain.utility)  # the order by U stays
    assert torch.equal(strict.lower_bound, plain.lower_bound)


def test_raising_clear_never_reorders_two_grasps_that_satisfy_the_same_levels() -> None:
    """(p_reach 0.6, p_clear 0.99) is below (0.99, 0.91) by U; both satisfy level 2 at θ_clear
    0.5 and 0.9, and a transform of p inside U (a logit shift) would swap them."""
    z = logits_of([[0.99, 0.6, 0.99], [0.99, 0.99, 0.91]])
    plain, strict = hierarchy().evaluate_logits(z), hierarchy(level=" >= 0.9").evaluate_logits(z)
    assert plain.level_satisfied.tolist() == strict.level_satisfied.tolist() == [2, 2]
    assert plain.utility[0] < plain.utility[1] and strict.utility[0] < strict.utility[1]
    shifted = z - torch.tensor([0.0, 0.0, math.log(0.9 / 0.1)], dtype=torch.float64)
    level_of = torch.tensor([0, 1, 1])
    u_shifted = maths.utility(shifted, level_of, 2)
    assert u_shifted[0] > u_shifted[1]  # what the definition rules out
