"""GRaCE-OPT and the baselines on a fixed synthetic context with smooth test criteria."""

from __future__ import annotations

import itertools
import math
import re

import pytest
import torch

import gracelang
from gracelang.context import Context
from gracelang.criteria.registry import Registry
from gracelang.errors import GraceRuntimeError, ParameterError
from gracelang.geometry import se3
from gracelang.optim import optimize

SOURCE = """
criterion high = test.height(height = 30 cm, sharpness = 40)
criterion down = test.upright(sharpness = 4)
priority 1: high
priority 2: down
optimize grace(samples = 12, steps = 6, inner_steps = 2, perturbations = 6,
               step_translation = 0.002, step_rotation = 0.05, sigma_translation = 2 cm,
               sigma_rotation = 0.3 rad, seed = 3)
"""


def start_grasps(n: int = 12, seed: int = 0) -> torch.Tensor:
    """Grasps below the height threshold, approach axes spread around the horizontal."""
    gen = torch.Generator().manual_seed(seed)
    xi = torch.randn(n, 6, generator=gen, dtype=torch.float64) * torch.tensor(
        [0.05, 0.05, 0.02, 1.0, 1.0, 1.0], dtype=torch.float64
    )
    T = se3.exp(xi)
    T[:, 2, 3] += 0.2
    return T


@pytest.fixture
def hierarchy(test_registry: Registry) -> gracelang.Hierarchy:
    return gracelang.compile_source(SOURCE, registry=test_registry)


def test_grace_improves_utility_over_its_initial_samples(hierarchy: gracelang.Hierarchy) -> None:
    result = optimize(hierarchy, Context(), initial=start_grasps())
    assert result.method == "grace" and len(result) == 12
    assert result.utility.max() > result.initial.utility.max()
    assert result.utility.mean() > result.initial.utility.mean().item() + 0.5
    assert list(result.utility) == sorted(result.utility, reverse=True)
    bests = [s.best_utility for s in result.history]
    assert bests == sorted(bests) and len(bests) == 7  # elitist: never worse; T + 1 entries


def test_same_seed_same_grasps(hierarchy: gracelang.Hierarchy) -> None:
    a = optimize(hierarchy, Context(), initial=start_grasps())
    b = optimize(hierarchy, Context(), initial=start_grasps())
    c = optimize(hierarchy, Context(), initial=start_grasps(), seed=4)
    assert torch.equal(a.grasps, b.grasps)
    assert not torch.equal(a.grasps, c.grasps)


@pytest.mark.parametrize("method", ["grace", "filter", "es", "gradient"])
def test_every_method_returns_the_same_result_type(
    hierarchy: gracelang.Hierarchy, method: str
) -> None:
    result = optimize(hierarchy, Context(), method, initial=start_grasps())
    assert isinstance(result, gracelang.OptimizationResult)
    assert result.grasps.shape == (12, 4, 4)
    assert (se3.rigidity_error(result.grasps) < 1e-9).all()
    assert set(result.probabilities) == {"high", "down"}
    assert result.level_satisfied.shape == (12,)
    assert result.timings["optimization"] >= 0 and result.evaluations >= 12
    if method != "filter":
        assert result.utility.mean() >= result.initial.utility.mean().item()


def test_gradient_steps_move_grasps_and_es_does_not_use_gradients(
    hierarchy: gracelang.Hierarchy,
) -> None:
    grad = optimize(hierarchy, Context(), "gradient", initial=start_grasps(), steps=5)
    assert grad.utility.mean() > grad.initial.utility.mean().item()
    es = optimize(hierarchy, Context(), "es", initial=start_grasps())
    assert es.params.get("inner_steps") is None


def test_overrides_beat_the_file_and_unknown_names_are_refused(
    hierarchy: gracelang.Hierarchy,
) -> None:
    result = optimize(hierarchy, Context(), initial=start_grasps(), steps=2)
    assert result.params["steps"] == 2 and result.params["perturbations"] == 6
    assert len(result.history) == 3
    with pytest.raises(ParameterError, match="unknown parameter 'temperature'"):
        optimize(hierarchy, Context(), initial=start_grasps(), temperature=3)


@pytest.mark.parametrize(
    ("name", "value", "written", "message"),
    [
        ("samples", -5, "-5", "parameter 'samples' of optimizer 'grace' is -5, outside its range"),
        ("steps", 2.5, "2.5", "parameter 'steps' of optimizer 'grace' takes a whole number"),
        ("anneal", 0.0, "0", "parameter 'anneal' of optimizer 'grace' is 0, outside its range"),
        ("lower_bound", "max", '"max"', "parameter 'lower_bound' of optimizer 'grace' cannot be"),
    ],
)
def test_overrides_are_checked_like_an_optimize_block(
    hierarchy: gracelang.Hierarchy,
    test_registry: Registry,
    name: str,
    value: object,
    written: str,
    message: str,
) -> None:
    """A keyword override gets the message the same value gets in the file's optimize block."""
    with pytest.raises(ParameterError, match=re.escape(message)):
        optimize(hierarchy, Context(), initial=start_grasps(), **{name: value})
    text = f"criterion h = test.height()\npriority 1: h\noptimize grace({name} = {written})\n"
    analysis = gracelang.analyze_source(text, registry=test_registry)
    assert any(d.message.startswith(message) for d in analysis.diagnostics), analysis.diagnostics


def test_no_object_and_no_initial_grasps_is_a_clear_error(hierarchy: gracelang.Hierarchy) -> None:
    with pytest.raises(GraceRuntimeError, match="no object cloud"):
        optimize(hierarchy, Context())


def test_adaptive_sigma_changes_with_success(hierarchy: gracelang.Hierarchy) -> None:
    """With annealing off (anneal = 1) Σ moves only through the 1/5 success rule."""

    def sigmas(adaptive: bool) -> list[tuple[float, float]]:
        result = optimize(
            hierarchy, Context(), initial=start_grasps(), adaptive=adaptive, anneal=1.0
        )
        return [(s.sigma_translation, s.sigma_rotation) for s in result.history]

    fixed, adapted = sigmas(False), sigmas(True)
    assert fixed == [(0.02, 0.3)] * len(fixed)
    assert adapted[:2] == fixed[:2]  # the rule acts after the first iteration's selection
    assert len({t for t, _ in adapted}) > 2 and all(math.isfinite(t) for t, _ in adapted)
    for t, r in adapted:  # translation and rotation widen and shrink together
        assert r / t == pytest.approx(0.3 / 0.02)


def test_anneal_shrinks_sigma_geometrically_to_its_fraction(
    hierarchy: gracelang.Hierarchy,
) -> None:
    result = optimize(hierarchy, Context(), initial=start_grasps(), anneal=0.25, steps=5)
    sigmas = [s.sigma_translation for s in result.history[1:]]  # [0] is the initial samples
    assert sigmas[0] == pytest.approx(0.02) and sigmas[-1] == pytest.approx(0.005)
    ratios = [b / a for a, b in itertools.pairwise(sigmas)]
    assert ratios == pytest.approx([0.25**0.25] * 4)
    constant = optimize(hierarchy, Context(), initial=start_grasps(), anneal=1.0, steps=5)
    assert [s.sigma_rotation for s in constant.history[1:]] == pytest.approx([0.3] * 5)


def test_anneal_must_be_a_fraction_in_0_1(test_registry: Registry) -> None:
    for bad in (0.0, 1.5):
        with pytest.raises(gracelang.GraceError, match="anneal"):
            source = SOURCE.replace("seed = 3", f"seed = 3, anneal = {bad}")
            gracelang.compile_source(source, registry=test_registry)


def test_save_npz_round_trips(hierarchy: gracelang.Hierarchy, tmp_path) -> None:
    import numpy as np

    result = optimize(hierarchy, Context(), initial=start_grasps())
    data = np.load(result.save_npz(tmp_path / "grasps.npz"))
    assert data["transforms"].shape == (12, 4, 4)
    assert np.allclose(data["utility"], result.utility)
    assert set(data["criteria"]) == {"high", "down"} and "p_high" in data
