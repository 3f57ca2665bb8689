"""GRaCE-OPT (paper Algorithm 1) and its ES-only ablation.

For t = 1..T: each of the R kept grasps spawns Θ children g · Exp(δ), δ ~ N(0, diag(σ_t², σ_r²));
each child climbs L for K gradient steps; parents and children are pooled and the R with the
highest U are kept. With K = 0 this is the plain evolution strategy (`es`). `adaptive` applies
the 1/5 success rule to Σ: widen when more than a fifth of the kept grasps are new children.
`anneal` < 1 shrinks Σ geometrically over the iterations, from Σ at t = 1 to anneal · Σ at t = T:
coarse steps find the good region, fine ones settle in it (the paper keeps Σ constant). Under a
deadline the schedule runs over the iterations the budget affords, so that the last iteration
that runs settles with the finest Σ even when it is not the T-th.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.geometry import se3
from gracelang.optim.deadline import Deadline, RoundCost
from gracelang.optim.result import IterationStats
from gracelang.optim.tangent import Evaluate, ascend

ProgressFn = Callable[[int, int, float], None]  # (iteration, total, best U so far)


@dataclass(frozen=True)
class EvolutionSettings:
    steps: int  # T
    perturbations: int  # Θ
    inner_steps: int  # K
    sigma_translation: float  # [m]
    sigma_rotation: float  # [rad]
    step_translation: float = 0.0
    step_rotation: float = 0.0
    grad_clip: float = 0.0
    adaptive: bool = False
    anneal: float = 1.0  # Σ_T / Σ_1
    focus: int = 0  # lineages perturbed when a deadline cuts the schedule short (0: all R)

    def progress(self, t: int) -> float:
        """How far outer iteration t (1-based) is along the schedule: (t - 1) / (T - 1)."""
        return 0.0 if self.steps <= 1 else (t - 1) / (self.steps - 1)

    def schedule(self, progress: float) -> float:
        """The factor on Σ at `progress` ∈ [0, 1] along the schedule: anneal^progress."""
        return self.anneal**progress


@dataclass(frozen=True)
class Population:
    grasps: torch.Tensor  # (R, 4, 4)
    logits: torch.Tensor  # (R, C)
    utility: torch.Tensor  # (R,)


def evolve(
    evaluate: Evaluate,
    start: Population,
    settings: EvolutionSettings,
    generator: torch.Generator,
    progress: ProgressFn | None = None,
    deadline: Deadline | None = None,
) -> tuple[Population, list[IterationStats], int]:
    """Run T iterations from the scored `start` (R grasps); returns the kept population, stats
    and the count of grasps evaluated for the children (the start's own are the caller's).
    With a `deadline`, an iteration perturbs only the best lineages it can afford and none runs
    that cannot afford one (`optim.deadline`)."""
    population = start
    sigma = torch.tensor(
        [settings.sigma_translation] * 3 + [settings.sigma_rotation] * 3, dtype=torch.float64
    )
    history = [_stats(0, population, sigma)]
    count = 0
    clock = deadline or Deadline()
    keep = len(start.grasps)
    cost = RoundCost(clock.round_cost(settings.perturbations), keep)  # by the parents perturbed
    along = 0.0  # progress along the schedule, never decreasing
    for t in range(1, settings.steps + 1):
        most = _lineages(clock, cost, keep, settings, t)
        parents = clock.affordable(cost, most)
        if parents == 0:
            break
        began = clock.now()
        along = max(along, settings.progress(t))
        if clock.budget is not None:  # anneal over the iterations the budget affords
            more = clock.rounds_after(cost(parents), cost(most), settings.steps - t)
            if more < settings.steps - t:
                along = max(along, _anytime_progress(t, more))
        sigma_t = sigma * settings.schedule(along)
        children, evaluated = _children(
            evaluate, _best(population, parents), settings, sigma_t, generator
        )
        count += evaluated
        population, from_children = _select(population, children, keep)
        history.append(_stats(t, population, sigma_t))
        if settings.adaptive:
            sigma = sigma * (1.22 if from_children > 0.2 else 0.82)
        if progress is not None:
            progress(t, settings.steps, history[-1].best_utility)
        cost.observe(parents, clock.now() - began)
    return population, history, count


def _lineages(
    clock: Deadline, cost: RoundCost, keep: int, settings: EvolutionSettings, t: int
) -> int:
    """The lineages iteration t may perturb: all R, unless the budget cannot carry R through
    the rest of the schedule; then the best `focus`, so that the budget buys the grasps to be
    returned more iterations rather than all R fewer (the deadline is marked as cutting)."""
    if settings.focus <= 0 or settings.focus >= keep or clock.budget is None:
        return keep
    rest = settings.steps - t + 1  # this iteration and those after it
    if clock.rounds_after(0.0, cost(keep), rest) == rest:
        return keep
    clock.cut = True
    return settings.focus


def _anytime_progress(t: int, more: int) -> float:
    """Progress along the schedule at iteration t when `more` iterations are still expected to
    follow it: (t - 1) / (t - 1 + more), 1 for the last one."""
    return 1.0 if more == 0 else (t - 1) / (t - 1 + more)


def _best(population: Population, count: int) -> Population:
    """The `count` grasps of highest U (ties: earlier first); the population itself if all."""
    if count >= len(population.utility):
        return population
    order = torch.sort(population.utility, descending=True, stable=True).indices[:count]
    return Population(population.grasps[order], population.logits[order], population.utility[order])


def _children(
    evaluate: Evaluate,
    parents: Population,
    settings: EvolutionSettings,
    sigma: torch.Tensor,
    generator: torch.Generator,
) -> tuple[Population, int]:
    base = parents.grasps.repeat_interleave(settings.perturbations, dim=0)
    noise = torch.randn(len(base), 6, dtype=torch.float64, generator=generator) * sigma
    kids, count = ascend(
        evaluate,
        se3.perturb(base, noise),
        settings.inner_steps,
        settings.step_translation,
        settings.step_rotation,
        settings.grad_clip,
    )
    with torch.no_grad():
        ev: Evaluation = evaluate(kids)
    return Population(kids, ev.logits, ev.utility), count + len(kids)


def _select(parents: Population, children: Population, keep: int) -> tuple[Population, float]:
    """The `keep` best of parents and children by U (ties: earlier first); share from children."""
    utility = torch.cat([parents.utility, children.utility])
    order = torch.sort(utility, descending=True, stable=True).indices[:keep]
    grasps = torch.cat([parents.grasps, children.grasps])[order]
    logits = torch.cat([parents.logits, children.logits])[order]
    from_children = float((order >= len(parents.utility)).double().mean())
    return Population(grasps, logits, utility[order]), from_children


def _stats(t: int, population: Population, sigma: torch.Tensor) -> IterationStats:
    return IterationStats(
        t,
        float(population.utility.max()),
        float(population.utility.mean()),
        float(sigma[0]),
        float(sigma[3]),
    )
