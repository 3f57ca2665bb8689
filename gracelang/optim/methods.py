"""The optimizer methods as a registry: each name of `gracelang.schema.methods` bound to the
function that runs it. The schemas (what a method accepts) are data in `schema`, so that the
language checks `optimize` blocks without torch; `METHODS` here is what `optimize` dispatches on.

Methods (the paper's Algorithm 1 and its baselines): `grace` (GRaCE-OPT), `filter` (sample n,
keep the best by U), `es` (evolution only, no gradient steps), `gradient` (gradient ascent on L
only, no selection).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.errors import GraceRuntimeError
from gracelang.optim.deadline import Deadline
from gracelang.optim.evolution import (
    EvolutionSettings,
    Population,
    ProgressFn,
    evolve,
)
from gracelang.optim.pool import PoolGrowth, start_from_pool
from gracelang.optim.result import IterationStats
from gracelang.optim.tangent import Evaluate, ascend
from gracelang.schema.methods import METHODS as SCHEMAS
from gracelang.schema.params import BackendSchema, ParamValue

Params = Mapping[str, ParamValue]


@dataclass(frozen=True)
class MethodRun:
    """What a method returns: the final population, the initial evaluation, stats, count, and
    the time of its own stages (`pool`: scoring the pool)."""

    final: Population
    first: Evaluation
    history: list[IterationStats]
    evaluations: int
    timings: Mapping[str, float] = field(default_factory=dict)  # [s], within the run
    first_grasps: torch.Tensor | None = None  # what `first` evaluates, when not the input


RunFn = Callable[
    [
        Evaluate,
        torch.Tensor,
        Params,
        torch.Generator,
        ProgressFn | None,
        PoolGrowth | None,
        Deadline,
    ],
    MethodRun,
]


@dataclass(frozen=True)
class Method:
    name: str
    schema: BackendSchema
    run: RunFn


METHODS: dict[str, Method] = {}


def method(*names: str) -> Callable[[RunFn], RunFn]:
    """Register `run` under `names`; each must have a schema in `gracelang.schema.methods`."""

    def decorate(run: RunFn) -> RunFn:
        for name in names:
            if name not in SCHEMAS:
                raise ValueError(f"method {name!r} has no schema in gracelang.schema.methods")
            METHODS[name] = Method(name, SCHEMAS[name], run)
        return run

    return decorate


def get_method(name: str) -> Method:
    if name not in METHODS:
        raise GraceRuntimeError(f"unknown method {name!r}; methods: {', '.join(METHODS)}")
    return METHODS[name]


def _first(evaluate: Evaluate, grasps: torch.Tensor, deadline: Deadline) -> Evaluation:
    """The first scoring, which the deadline must leave time for (`optim.deadline`)."""
    began = deadline.now()
    with torch.no_grad():
        first = evaluate(grasps)
    deadline.scored_first(len(grasps), began)
    return first


def _scored(grasps: torch.Tensor, evaluation: Evaluation) -> Population:
    return Population(grasps, evaluation.logits, evaluation.utility)


@method("grace", "es")
def _evolution(
    evaluate: Evaluate,
    grasps: torch.Tensor,
    params: Params,
    generator: torch.Generator,
    progress: ProgressFn | None,
    grow: PoolGrowth | None,
    deadline: Deadline,
) -> MethodRun:
    """From `grasps` (pool > 0: the pool, see `gracelang.optim.pool`, grown by `grow` while it
    holds too few feasible grasps; else the R samples)."""
    settings = EvolutionSettings(
        steps=int(params["steps"]),
        perturbations=int(params["perturbations"]),
        inner_steps=int(params.get("inner_steps", 0)),
        sigma_translation=float(params["sigma_translation"]),
        sigma_rotation=float(params["sigma_rotation"]),
        step_translation=float(params.get("step_translation", 0.0)),
        step_rotation=float(params.get("step_rotation", 0.0)),
        grad_clip=float(params.get("grad_clip", 0.0)),
        adaptive=bool(params["adaptive"]),
        anneal=float(params["anneal"]),
        focus=int(params.get("top", 0)),
    )
    if int(params.get("pool", 0)) > 0:
        start = time.perf_counter()
        keep, spacing = int(params["samples"]), float(params["spacing"])
        population, first, grasps = start_from_pool(evaluate, grasps, keep, spacing, grow, deadline)
        timings = {"pool": time.perf_counter() - start}
    else:
        first = _first(evaluate, grasps, deadline)
        population, timings = _scored(grasps, first), {}
    population, history, count = evolve(
        evaluate, population, settings, generator, progress, deadline
    )
    return MethodRun(population, first, history, count + len(grasps), timings, grasps)


@method("filter")
def _filter(
    evaluate: Evaluate,
    grasps: torch.Tensor,
    params: Params,
    generator: torch.Generator,
    progress: ProgressFn | None,
    grow: PoolGrowth | None,
    deadline: Deadline,
) -> MethodRun:
    ev = _first(evaluate, grasps, deadline)
    stats = IterationStats(0, float(ev.utility.max()), float(ev.utility.mean()))
    return MethodRun(_scored(grasps, ev), ev, [stats], len(grasps))


@method("gradient")
def _gradient(
    evaluate: Evaluate,
    grasps: torch.Tensor,
    params: Params,
    generator: torch.Generator,
    progress: ProgressFn | None,
    grow: PoolGrowth | None,
    deadline: Deadline,
) -> MethodRun:
    first = _first(evaluate, grasps, deadline)
    history = [IterationStats(0, float(first.utility.max()), float(first.utility.mean()))]
    current, count, ev = grasps, len(grasps), first
    steps = int(params["steps"])
    cost = deadline.round_cost(len(grasps))
    for t in range(1, steps + 1):
        if not deadline.allows(cost):
            break
        began = deadline.now()
        current, n = ascend(
            evaluate,
            current,
            1,
            float(params["step_translation"]),
            float(params["step_rotation"]),
            float(params["grad_clip"]),
        )
        count += n
        with torch.no_grad():
            ev = evaluate(current)
        history.append(IterationStats(t, float(ev.utility.max()), float(ev.utility.mean())))
        if progress is not None:
            progress(t, steps, history[-1].best_utility)
        cost = deadline.now() - began
    return MethodRun(_scored(current, ev), first, history, count)
