"""Deadlines: the anytime optimizer stops between rounds, and changes nothing without one."""

from __future__ import annotations

import pytest
import torch

import gracelang
from gracelang.context import Context
from gracelang.criteria.registry import Registry
from gracelang.errors import GraceRuntimeError, ParameterError
from gracelang.optim import deadline as deadline_module
from gracelang.optim import optimize
from gracelang.optim.deadline import DeadlineError
from tests.optim.test_optimize import SOURCE, start_grasps

METHODS = ("grace", "es", "gradient", "filter")


@pytest.fixture
def hierarchy(test_registry: Registry) -> gracelang.Hierarchy:
    return gracelang.compile_source(SOURCE, registry=test_registry)


class Ticks:
    """A clock that advances `step` seconds at every reading, from 0."""

    def __init__(self, step: float) -> None:
        self.t, self.step = 0.0, step

    def __call__(self) -> float:
        self.t += self.step
        return self.t


@pytest.mark.parametrize("method", METHODS)
def test_no_deadline_and_an_ample_one_give_the_same_grasps(
    hierarchy: gracelang.Hierarchy, method: str
) -> None:
    plain = optimize(hierarchy, Context(), method, initial=start_grasps())
    none = optimize(hierarchy, Context(), method, initial=start_grasps(), deadline=None)
    ample = optimize(hierarchy, Context(), method, initial=start_grasps(), deadline=3600.0)
    assert torch.equal(plain.grasps, none.grasps) and torch.equal(plain.grasps, ample.grasps)
    assert not plain.deadline_cut and not ample.deadline_cut
    assert plain.iterations == ample.iterations == len(plain.history) - 1


def test_a_sampled_scene_gives_the_same_seed_0_grasps_with_and_without_a_deadline(
    hierarchy: gracelang.Hierarchy,
) -> None:
    """The pool path (sampler, pool growth) on a small cloud: unchanged by an ample budget."""
    points = start_grasps(300, seed=5)[:, :3, 3].numpy()
    context = Context.from_arrays(points)
    plain = optimize(hierarchy, context, pool=40, pool_max=80, seed=0)
    timed = optimize(hierarchy, context, pool=40, pool_max=80, seed=0, deadline=3600.0)
    assert torch.equal(plain.grasps, timed.grasps)
    assert plain.timings.keys() == timed.timings.keys()


def test_the_deadline_cuts_the_iterations_and_keeps_the_best_so_far(
    hierarchy: gracelang.Hierarchy, monkeypatch: pytest.MonkeyPatch
) -> None:
    full = optimize(hierarchy, Context(), initial=start_grasps(), perturbations=1)
    monkeypatch.setattr(deadline_module, "clock", Ticks(0.1))
    cut = optimize(
        hierarchy, Context(), initial=start_grasps(), perturbations=1, deadline=1.5, started=0.0
    )
    assert cut.deadline_cut and 0 < cut.iterations < full.iterations == 6
    assert len(cut.history) == cut.iterations + 1
    assert cut.utility.max() >= cut.initial.utility.max().item()
    assert cut.params["deadline"] == 1.5


def test_a_budget_too_short_for_the_first_scoring_is_an_error(
    hierarchy: gracelang.Hierarchy, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(deadline_module, "clock", Ticks(0.2))
    with pytest.raises(DeadlineError, match=r"deadline of 0\.100 s is too short.*took") as e:
        optimize(hierarchy, Context(), initial=start_grasps(), deadline=0.1, started=0.0)
    assert isinstance(e.value, GraceRuntimeError) and e.value.budget == 0.1
    assert e.value.needed > 0.1


def test_a_deadline_is_checked_like_every_parameter(hierarchy: gracelang.Hierarchy) -> None:
    with pytest.raises(ParameterError, match="deadline"):
        optimize(hierarchy, Context(), initial=start_grasps(), deadline=-1.0)
