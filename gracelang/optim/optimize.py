"""`optimize`: sample grasps with q0 and improve them against a compiled hierarchy.

Methods (DESIGN.md §1): `grace` (GRaCE-OPT), `filter` (sample n, keep the best by U), `es`
(evolution only, no gradient steps), `gradient` (gradient ascent on L only, no selection).
Parameters come from the method's schema defaults, then the file's `optimize` block (when it
names the same method), then the caller's overrides.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.compiler.hierarchy import Hierarchy, as_grasps
from gracelang.context import Context
from gracelang.errors import GraceRuntimeError
from gracelang.lang.values import ParamValue
from gracelang.optim.evolution import EvolutionSettings, Population, ProgressFn, evolve
from gracelang.optim.methods import METHODS
from gracelang.optim.result import IterationStats, OptimizationResult
from gracelang.optim.tangent import ascend
from gracelang.sampling import AntipodalSampler, Sampler
from gracelang.threads import single_thread


def resolve_params(
    hierarchy: Hierarchy, method: str | None, overrides: Mapping[str, Any]
) -> tuple[str, dict[str, ParamValue]]:
    """The method and its full parameter set; unknown names are an error that lists valid ones."""
    spec = hierarchy.spec.optimize
    method = method or spec.method
    if method not in METHODS:
        raise GraceRuntimeError(f"unknown method {method!r}; methods: {', '.join(METHODS)}")
    schema = METHODS[method]
    params: dict[str, ParamValue] = {p.name: p.default for p in schema.params}  # type: ignore
    if spec.method == method:
        params.update({k: v for k, v in spec.params.items() if k in spec.explicit})
    unknown = sorted(set(overrides) - set(params))
    if unknown:
        raise GraceRuntimeError(
            f"method {method!r} takes no parameter {unknown}; valid: {', '.join(params)}"
        )
    params.update({k: v for k, v in overrides.items() if v is not None})
    return method, params


def optimize(
    hierarchy: Hierarchy,
    context: Context,
    method: str | None = None,
    *,
    sampler: Sampler | None = None,
    initial: Any = None,
    progress: ProgressFn | None = None,
    **overrides: Any,
) -> OptimizationResult:
    """Find grasps for `hierarchy` in `context`; see the module doc for methods and parameters.

    `initial` (n, 4, 4) replaces sampling; otherwise `sampler` (default: antipodal) draws
    `samples` grasps on `context.object`. Runs on one torch thread (see `gracelang.threads`).
    """
    with single_thread():
        return _optimize(hierarchy, context, method, sampler, initial, progress, overrides)


def _optimize(
    hierarchy: Hierarchy,
    context: Context,
    method: str | None,
    sampler: Sampler | None,
    initial: Any,
    progress: ProgressFn | None,
    overrides: Mapping[str, Any],
) -> OptimizationResult:
    method, params = resolve_params(hierarchy, method, overrides)
    seed = int(params["seed"])  # type: ignore[arg-type]
    generator = torch.Generator().manual_seed(seed)
    start = time.perf_counter()
    grasps = _initial(context, initial, sampler, int(params["samples"]), seed)  # type: ignore
    sampled = time.perf_counter()
    weighting = str(params.get("lower_bound", "uniform"))

    def evaluate(T: torch.Tensor) -> Evaluation:
        return hierarchy.evaluate(T, context, weighting)

    run = {"grace": _evolution, "es": _evolution, "filter": _filter, "gradient": _gradient}
    final, first, history, count = run[method](evaluate, grasps, params, generator, progress)
    done = time.perf_counter()
    order = torch.sort(final.utility, descending=True, stable=True).indices
    final_grasps = final.grasps[order].detach()
    evaluation = hierarchy.evaluate_logits(final.logits[order], weighting)
    timings = {"sampling": sampled - start, "optimization": done - sampled}
    return OptimizationResult(
        method, params, final_grasps, evaluation, first, tuple(history), timings, count
    )


def _initial(
    context: Context, initial: Any, sampler: Sampler | None, n: int, seed: int
) -> torch.Tensor:
    if initial is not None:
        return as_grasps(initial)
    if context.object is None:
        raise GraceRuntimeError(
            "the context has no object cloud to sample grasps on; pass "
            "`initial` grasps or build the context with object points"
        )
    return (sampler or AntipodalSampler()).sample(context.object, n, seed)


def _evolution(evaluate, grasps, params, generator, progress):  # type: ignore[no-untyped-def]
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
    )
    population, history, count = evolve(evaluate, grasps, settings, generator, progress)
    with torch.no_grad():
        first = evaluate(grasps)
    return population, first, history, count + len(grasps)


def _scored(grasps: torch.Tensor, evaluation: Evaluation) -> Population:
    return Population(grasps, evaluation.logits, evaluation.utility)


def _filter(evaluate, grasps, params, generator, progress):  # type: ignore[no-untyped-def]
    with torch.no_grad():
        ev = evaluate(grasps)
    stats = IterationStats(0, float(ev.utility.max()), float(ev.utility.mean()))
    return _scored(grasps, ev), ev, [stats], len(grasps)


def _gradient(evaluate, grasps, params, generator, progress):  # type: ignore[no-untyped-def]
    with torch.no_grad():
        first = evaluate(grasps)
    history = [IterationStats(0, float(first.utility.max()), float(first.utility.mean()))]
    current, count, ev = grasps, len(grasps), first
    for t in range(1, int(params["steps"]) + 1):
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
            progress(t, int(params["steps"]), history[-1].best_utility)
    return _scored(current, ev), first, history, count
