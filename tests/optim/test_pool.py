"""The feasible pool of `grace` and `es`: drawn, scored once, counted; the lineages start from
its best, spaced apart when asked; `pool = 0` is the paper's start from R draws."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest
import torch

import gracelang
from gracelang.compiler.evaluation import Evaluation
from gracelang.context import Context, ObjectCloud
from gracelang.criteria.registry import Registry
from gracelang.geometry import se3
from gracelang.optim import optimize
from gracelang.optim.evolution import EvolutionSettings, Population, evolve
from gracelang.optim.spacing import spaced_best, spaced_order
from tests.optim.test_optimize import SOURCE, start_grasps

R, T, THETA, K = 6, 3, 2, 2  # samples, steps, perturbations, inner_steps
SMALL = {"samples": R, "steps": T, "perturbations": THETA, "inner_steps": K}


@dataclass
class FakeSampler:
    """q0 that records how many grasps it was asked for, and with which seeds; `lift` [m]
    raises its grasps (0.5 m puts all of them above the test hierarchy's height threshold)."""

    lift: float = 0.0
    asked: list[int] = field(default_factory=list)
    seeds: list[int] = field(default_factory=list)

    def sample(self, cloud: ObjectCloud, n: int, seed: int) -> torch.Tensor:
        self.asked.append(n)
        self.seeds.append(seed)
        grasps = start_grasps(n, seed)
        grasps[:, 2, 3] += self.lift
        return grasps


@pytest.fixture
def hierarchy(test_registry: Registry) -> gracelang.Hierarchy:
    return gracelang.compile_source(SOURCE, registry=test_registry)


@pytest.fixture
def context() -> Context:
    return Context(object=ObjectCloud(np.zeros((4, 3))))


def children_evaluated() -> int:
    return T * R * THETA * (K + 1)  # K gradient steps and one scoring per child


@pytest.mark.parametrize("method", ["grace", "es"])
def test_the_pool_is_drawn_scored_once_and_counted(
    hierarchy: gracelang.Hierarchy, context: Context, method: str
) -> None:
    sampler = FakeSampler()
    result = optimize(
        hierarchy, context, method, sampler=sampler, pool=40, pool_max=0, **_for(method)
    )
    assert sampler.asked == [40]
    assert len(result) == R  # R stays `samples`
    assert result.initial.utility.shape == (40,)  # `initial` reports the pool
    inner = K if method == "grace" else 0
    assert result.evaluations == 40 + T * R * THETA * (inner + 1)
    assert result.timings["pool"] >= 0 and result.timings["sampling"] >= 0


def test_a_pool_with_too_few_satisfying_grasps_doubles_up_to_pool_max(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    """No draw of `start_grasps` is high enough for level 1: the pool doubles, each round with
    its own seed, to `pool_max`; every grasp drawn is scored, reported and counted."""
    sampler = FakeSampler()
    result = optimize(hierarchy, context, sampler=sampler, pool=40, pool_max=300, **SMALL)
    assert sampler.asked == [40, 40, 80, 140]  # 40 -> 80 -> 160 -> 300
    assert len(set(sampler.seeds)) == 4
    assert result.initial.utility.shape == (300,)
    assert result.evaluations == 300 + children_evaluated()
    assert len(result) == R


def test_a_pool_with_top_satisfying_grasps_does_not_grow(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    """Raised grasps hold both levels (high, and some upright): `top` of them stop the growth."""
    sampler = FakeSampler(lift=0.5)
    result = optimize(hierarchy, context, sampler=sampler, pool=40, pool_max=300, top=3, **SMALL)
    satisfied = result.initial.level_satisfied == result.initial.n_levels
    assert 3 <= int(satisfied.sum()) < 40  # enough, and not every grasp: the test can tell
    assert sampler.asked == [40]


def test_feasible_means_every_constraint_and_leaves_the_task_preferences_out() -> None:
    from gracelang.optim.pool import PoolGrowth, constraint_columns

    backends = ["stability.net", "intention.region", "collision.robot", "test.height"]
    columns = constraint_columns(backends)
    assert columns == (0, 2, 3)
    logits = torch.tensor([[5.0, -5.0, 5.0, 5.0], [5.0, 5.0, -5.0, 5.0], [5.0, 5.0, 5.0, 5.0]])
    scored = Evaluation(tuple(backends), logits.double(), (0, 1, 1, 1), 2)
    growth = PoolGrowth(lambda n, r: torch.zeros(0, 4, 4), 1, 10, columns)
    assert growth.feasible(scored) == 2  # the first despite its preference, not the second


def test_the_population_starts_from_the_pools_best(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    pool = start_grasps(40, seed=5)
    result = optimize(hierarchy, context, initial=pool, pool=40, **{**SMALL, "steps": 0})
    best = torch.sort(result.initial.utility, descending=True).values[:R]
    assert torch.allclose(torch.as_tensor(result.utility), best.double())
    assert result.history[0].best_utility == pytest.approx(float(best[0]))
    assert result.utility.max() > np.median(result.initial.utility.numpy())


def test_the_pool_beats_r_draws_when_few_grasps_are_good(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    """Six draws hold no grasp as high as the best of sixty; the population keeps the latter."""
    off = optimize(hierarchy, context, sampler=FakeSampler(), pool=0, **SMALL)
    on = optimize(hierarchy, context, sampler=FakeSampler(), pool=60, **SMALL)
    assert on.history[0].best_utility > off.history[0].best_utility
    assert on.utility[0] >= off.utility[0]


def test_pool_zero_is_the_papers_start_from_r_draws(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    """R draws in the sampler's order, scored once, evolved: what `evolve` does on its own."""
    sampler = FakeSampler()
    result = optimize(hierarchy, context, sampler=sampler, pool=0, seed=3, **SMALL)
    assert sampler.asked == [R] and "pool" not in result.timings
    assert result.evaluations == R + children_evaluated()

    def evaluate(grasps: torch.Tensor) -> Evaluation:
        return hierarchy.evaluate(grasps, context, "uniform")

    drawn = start_grasps(R, 3)
    with torch.no_grad():
        first = evaluate(drawn)
    p = result.params
    settings = EvolutionSettings(
        T, THETA, K, float(p["sigma_translation"]), float(p["sigma_rotation"]),
        float(p["step_translation"]), float(p["step_rotation"]), anneal=float(p["anneal"]),
    )  # fmt: skip
    gen = torch.Generator().manual_seed(3)
    final, _, _ = evolve(evaluate, Population(drawn, first.logits, first.utility), settings, gen)
    order = torch.sort(final.utility, descending=True, stable=True).indices
    assert torch.equal(result.grasps, final.grasps[order])
    assert torch.equal(result.initial.logits, first.logits)


def test_spaced_best_keeps_the_picks_apart_in_order_of_utility() -> None:
    """Ten near-copies of the best grasp and ten spread ones: one copy, then the spread ones."""
    gen = torch.Generator().manual_seed(0)
    copies = se3.exp(torch.randn(10, 6, generator=gen, dtype=torch.float64) * 1e-4)
    spread = se3.exp(
        torch.randn(10, 6, generator=gen, dtype=torch.float64)
        * torch.tensor([0.5, 0.5, 0.5, 0.0, 0.0, 0.0], dtype=torch.float64)
    )
    grasps = torch.cat([copies, spread])
    utility = torch.cat([torch.linspace(0, -0.1, 10), torch.linspace(-1, -2, 10)])
    pick = spaced_best(grasps, utility, 6, spacing=0.05)
    assert pick[0] == 0 and not (pick[1:] < 10).any()  # one copy, the best
    d = se3.distance(grasps[pick][:, None], grasps[pick][None])
    assert (d[~torch.eye(6, dtype=torch.bool)] >= 0.05).all()
    assert (torch.diff(utility[pick]) <= 0).all()  # in order of U
    assert torch.equal(spaced_best(grasps, utility, 6, spacing=0.0), torch.arange(6))


def test_spaced_best_fills_with_the_best_of_the_rest_when_too_few_lie_apart() -> None:
    grasps = se3.exp(torch.randn(8, 6, dtype=torch.float64) * 1e-4)  # all within 1 mm
    utility = torch.linspace(0, -1, 8)
    pick = spaced_best(grasps, utility, 5, spacing=0.05)
    assert torch.equal(pick, torch.arange(5))  # the first is spaced, four fill in order
    assert len(spaced_best(grasps, utility, 20, spacing=0.05)) == 8


def test_spacing_reaches_the_population(hierarchy: gracelang.Hierarchy, context: Context) -> None:
    pool = start_grasps(60, seed=2)
    at_once = {**SMALL, "steps": 0}
    result = optimize(hierarchy, context, initial=pool, pool=60, spacing=0.06, **at_once)
    d = se3.distance(result.grasps[:, None], result.grasps[None])
    assert (d[~torch.eye(R, dtype=torch.bool)] >= 0.06).all()
    tight = optimize(hierarchy, context, initial=pool, pool=60, **at_once)
    assert tight.utility.mean() >= result.utility.mean()  # spacing gives up some U


def _for(method: str) -> dict[str, int]:
    return SMALL if method == "grace" else {k: v for k, v in SMALL.items() if k != "inner_steps"}


def test_top_spacing_puts_grasps_apart_first_and_keeps_every_grasp(
    hierarchy: gracelang.Hierarchy, context: Context
) -> None:
    pool = start_grasps(40)
    plain = optimize(hierarchy, context, initial=pool, pool=40, **SMALL)
    spaced = optimize(hierarchy, context, initial=pool, pool=40, top_spacing=0.03, **SMALL)
    rows = [torch.sort(r.grasps.flatten(1), 0).values for r in (plain, spaced)]
    assert torch.equal(*rows)  # the same population, reordered
    top = spaced.grasps[:3]
    d = se3.distance(top[:, None], top[None])
    assert (d[~torch.eye(3, dtype=torch.bool)] >= 0.03).all()
    assert spaced.utility[0] == plain.utility[0]  # the best grasp stays first
    assert list(plain.utility) == sorted(plain.utility, reverse=True)


def test_spaced_order_is_a_permutation_and_zero_is_the_utility_order() -> None:
    gen = torch.Generator().manual_seed(1)
    grasps = se3.exp(torch.randn(30, 6, generator=gen, dtype=torch.float64) * 0.02)
    utility = torch.randn(30, generator=gen, dtype=torch.float64)
    order = spaced_order(grasps, utility, 0.02)
    assert sorted(order.tolist()) == list(range(30))
    by_u = torch.sort(utility, descending=True, stable=True).indices
    assert torch.equal(spaced_order(grasps, utility, 0.0), by_u)
    assert order[0] == by_u[0]


def test_under_a_deadline_the_pool_grows_only_within_its_share_of_the_budget(
    hierarchy: gracelang.Hierarchy, context: Context, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each reading of the clock advances 10 ms and a grasp drawn and scored costs 3 ms:
    the pool of 40 grows to 80 (the round ends within half of 0.5 s), not to 160 (it would
    not), though the whole budget would afford that round too; the rest of the budget goes to
    the outer iterations."""
    from gracelang.optim import deadline as deadline_module
    from gracelang.optim import pool as pool_module

    now = [0.0]

    def ticks() -> float:
        now[0] += 0.01
        return now[0]

    monkeypatch.setattr(deadline_module, "clock", ticks)
    monkeypatch.setattr(pool_module, "_growth_cost", lambda clock, count: 0.003 * count)

    def asked() -> list[int]:
        sampler, now[0] = FakeSampler(), 0.0
        budget = {"deadline": 0.5, "started": 0.0}
        optimize(hierarchy, context, sampler=sampler, pool=40, pool_max=300, **budget, **SMALL)
        return sampler.asked

    assert asked() == [40, 40]
    monkeypatch.setattr(pool_module, "GROWTH_SHARE", 1.0)
    assert asked()[:3] == [40, 40, 80]
