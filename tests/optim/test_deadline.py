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


@pytest.mark.parametrize(
    ("method", "steps"), [*((m, 6) for m in METHODS if m != "filter"), ("grace", 1), ("filter", 0)]
)
def test_no_deadline_and_an_ample_one_give_the_same_grasps(
    hierarchy: gracelang.Hierarchy, method: str, steps: int
) -> None:
    """Steps 1 too: a run of one iteration is the last the budget affords and the first."""
    given = {"steps": steps} if steps else {}  # `filter` has no iterations
    plain = optimize(hierarchy, Context(), method, initial=start_grasps(), **given)
    none = optimize(hierarchy, Context(), method, initial=start_grasps(), deadline=None, **given)
    ample = optimize(hierarchy, Context(), method, initial=start_grasps(), deadline=3600.0, **given)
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


def test_affordable_counts_the_rounds_that_end_within_the_budget(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A round of n units costing 1 + n/10 s with 4 s left affords 30 units; none with 0.5 s."""
    monkeypatch.setattr(deadline_module, "clock", lambda: 6.0)
    deadline = deadline_module.Deadline(10.0, start=0.0)
    assert deadline.affordable(lambda n: 1 + n / 10, 50) == 30 and deadline.cut
    assert deadline_module.Deadline(10.0, start=-3.5).affordable(lambda n: 1 + n / 10, 50) == 0
    ample = deadline_module.Deadline(100.0, start=0.0)
    assert ample.affordable(lambda n: 1 + n / 10, 50) == 50 and not ample.cut
    assert deadline_module.Deadline().affordable(lambda n: 1e9, 50) == 50


def test_a_round_cost_keeps_its_fixed_share_when_the_count_shrinks() -> None:
    cost = deadline_module.RoundCost(first_estimate=0.01, most=50)
    assert cost(50) == pytest.approx(0.5)
    share = deadline_module.FIXED_SHARE
    assert cost(10) == pytest.approx(0.5 * (share + (1 - share) * 10 / 50))  # before any round
    cost.observe(50, 0.2)
    assert cost(50) == pytest.approx(0.2)
    assert cost(10) == pytest.approx(0.2 * (share + (1 - share) * 10 / 50))
    assert cost(10) > 0.2 * 10 / 50  # never the linear share alone


def test_a_short_budget_refines_the_best_lineages_it_can_afford(
    hierarchy: gracelang.Hierarchy, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Where a whole iteration does not fit, an iteration on the best lineages runs."""
    import gracelang.optim.evolution as evolution

    perturbed: list[int] = []
    children = evolution._children

    def counting(evaluate, parents, *rest):  # type: ignore[no-untyped-def]
        perturbed.append(len(parents.utility))
        return children(evaluate, parents, *rest)

    class Linear(deadline_module.RoundCost):
        def __call__(self, count: int) -> float:
            return 0.2 * count  # a whole iteration of 12 lineages: 2.4 s, more than the budget

    monkeypatch.setattr(evolution, "_children", counting)
    monkeypatch.setattr(evolution, "RoundCost", Linear)
    monkeypatch.setattr(deadline_module, "clock", Ticks(0.01))
    grasps = start_grasps()
    cut = optimize(hierarchy, Context(), initial=grasps, deadline=1.0, started=0.0)
    kept = int(cut.params["samples"])
    assert cut.deadline_cut and perturbed and all(0 < n < kept for n in perturbed)
    assert cut.utility.max() >= cut.initial.utility.max().item()


def test_rounds_after_counts_the_rounds_that_follow_one_within_the_budget(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """With 4 s left, a 1 s round leaves room for three of 1 s, one of 2.5 s, none of 4 s."""
    monkeypatch.setattr(deadline_module, "clock", lambda: 6.0)
    deadline = deadline_module.Deadline(10.0, start=0.0)
    assert deadline.rounds_after(1.0, 1.0, 9) == 3
    assert deadline.rounds_after(1.0, 1.0, 2) == 2
    assert deadline.rounds_after(1.0, 2.5, 9) == 1
    assert deadline.rounds_after(1.0, 4.0, 9) == 0
    assert deadline.rounds_after(5.0, 1.0, 9) == 0
    assert deadline_module.Deadline().rounds_after(1e9, 1e9, 9) == 9


@pytest.mark.parametrize("budget, iterations", [(2.5, 2), (3.5, 3)])
def test_sigma_is_annealed_over_the_iterations_the_budget_affords(
    hierarchy: gracelang.Hierarchy,
    monkeypatch: pytest.MonkeyPatch,
    budget: float,
    iterations: int,
) -> None:
    """An iteration that costs 1 s: a budget that affords `iterations` of T = 6 runs them from
    the first Σ to anneal · Σ, as a run of T = `iterations` without a deadline does."""
    import gracelang.optim.evolution as evolution

    class Second(deadline_module.RoundCost):
        def __call__(self, count: int) -> float:
            return 1.0

    now = [0.0]
    children = evolution._children

    def one_second(*args):  # type: ignore[no-untyped-def]
        now[0] += 1.0
        return children(*args)

    monkeypatch.setattr(evolution, "RoundCost", Second)
    monkeypatch.setattr(evolution, "_children", one_second)
    monkeypatch.setattr(deadline_module, "clock", lambda: now[0])
    grasps = start_grasps()
    cut = optimize(hierarchy, Context(), initial=grasps, deadline=budget, started=0.0)
    plain = optimize(hierarchy, Context(), initial=grasps, steps=iterations)
    assert cut.iterations == iterations and cut.deadline_cut
    sigmas = [h.sigma_translation for h in cut.history[1:]]
    assert sigmas == pytest.approx([h.sigma_translation for h in plain.history[1:]])
    assert sigmas[-1] == pytest.approx(0.2 * sigmas[0])


@pytest.mark.parametrize("budget, focused", [(1.0, True), (100.0, False)])
def test_a_budget_short_of_the_schedule_perturbs_only_the_lineages_to_be_returned(
    hierarchy: gracelang.Hierarchy, monkeypatch: pytest.MonkeyPatch, budget: float, focused: bool
) -> None:
    """T = 6 iterations of 0.5 s on all R = 12 lineages, 0.125 s on 4: 1 s cannot carry all 12
    through the schedule, so each iteration perturbs the best `top` = 4 and all six run (two
    would on all 12); 100 s can, and every iteration perturbs all 12."""
    import gracelang.optim.evolution as evolution

    class Fixed(deadline_module.RoundCost):
        def __call__(self, count: int) -> float:
            return 0.5 if count == 12 else 0.125

    now = [0.0]
    perturbed: list[int] = []
    children = evolution._children

    def timed(evaluate, parents, *rest):  # type: ignore[no-untyped-def]
        perturbed.append(len(parents.utility))
        now[0] += 0.5 if len(parents.utility) == 12 else 0.125
        return children(evaluate, parents, *rest)

    monkeypatch.setattr(evolution, "RoundCost", Fixed)
    monkeypatch.setattr(evolution, "_children", timed)
    monkeypatch.setattr(deadline_module, "clock", lambda: now[0])
    grasps = start_grasps()
    run = optimize(hierarchy, Context(), initial=grasps, deadline=budget, top=4, started=0.0)
    assert perturbed == ([4] * 6 if focused else [12] * 6)
    assert run.deadline_cut == focused
