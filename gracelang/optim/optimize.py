"""`optimize`: sample grasps with q0 and improve them against a compiled hierarchy.

The methods are the registry in `gracelang.optim.methods`. Parameters come from the method's
schema defaults, then the file's `optimize` block (when it names the same method), then the
caller's overrides, which are checked against the same schema as the block
(`gracelang.schema.check`).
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
from gracelang.optim.deadline import Deadline
from gracelang.optim.evolution import ProgressFn
from gracelang.optim.methods import get_method
from gracelang.optim.pool import PoolGrowth, constraint_columns
from gracelang.optim.result import OptimizationResult
from gracelang.optim.spacing import spaced_order
from gracelang.sampling import AntipodalSampler, Sampler
from gracelang.schema.check import check_values
from gracelang.schema.methods import method_owner
from gracelang.schema.params import ParamValue
from gracelang.threads import single_thread

ROUND_SEED_STRIDE = 1_000_003  # the pool's r-th extra draw uses seed + r · stride


def resolve_params(
    hierarchy: Hierarchy, method: str | None, overrides: Mapping[str, Any]
) -> tuple[str, dict[str, ParamValue]]:
    """The method and its full parameter set; a bad override raises `ParameterError` with the
    message an `optimize` block would get."""
    spec = hierarchy.spec.optimize
    method = method or spec.method
    schema = get_method(method).schema
    params: dict[str, ParamValue] = {
        p.name: p.default for p in schema.params if p.default is not None
    }
    if spec.method == method:
        params.update({k: v for k, v in spec.params.items() if k in spec.explicit})
    given = {k: v for k, v in overrides.items() if v is not None}
    params.update(check_values(schema, given, method_owner(method)))
    return method, params


def optimize(
    hierarchy: Hierarchy,
    context: Context,
    method: str | None = None,
    *,
    sampler: Sampler | None = None,
    initial: Any = None,
    progress: ProgressFn | None = None,
    started: float | None = None,
    **overrides: Any,
) -> OptimizationResult:
    """Find grasps for `hierarchy` in `context`; see the module doc for methods and parameters.

    `initial` (n, 4, 4) replaces sampling; otherwise `sampler` (default: antipodal, for the
    context's robot's gripper) draws
    `samples` grasps on `context.object`, or `pool` of them for a method with a pool (`grace`,
    `es`: the population starts from the best `samples` of the pool, or of `initial`; see
    `gracelang.optim.pool`). Runs on one torch thread (see `gracelang.threads`).

    `deadline` [s] (an override of every method) makes it anytime: it returns the best grasps
    found within the budget, counted from `started` (a `time.perf_counter()` value; default:
    now), and `DeadlineError` if the first scoring does not fit (`gracelang.optim.deadline`).
    """
    begin = time.perf_counter() if started is None else started
    with single_thread():
        return _optimize(hierarchy, context, method, sampler, initial, progress, overrides, begin)


def _optimize(
    hierarchy: Hierarchy,
    context: Context,
    method: str | None,
    sampler: Sampler | None,
    initial: Any,
    progress: ProgressFn | None,
    overrides: Mapping[str, Any],
    begin: float,
) -> OptimizationResult:
    hierarchy = hierarchy.specialize(context)  # the levels that apply to its task and object
    method, params = resolve_params(hierarchy, method, overrides)
    budget = float(params.get("deadline", 0.0))
    deadline = Deadline(budget if budget > 0 else None, begin)
    seed = int(params["seed"])
    sampler = sampler or AntipodalSampler.for_robot(context.robot_description)
    generator = torch.Generator().manual_seed(seed)
    start = time.perf_counter()
    grasps = _initial(context, initial, sampler, drawn_count(params), seed)
    sampled = time.perf_counter()
    weighting = str(params.get("lower_bound", "uniform"))

    def evaluate(T: torch.Tensor) -> Evaluation:
        return hierarchy.evaluate(T, context, weighting)

    drawing = [0.0]  # [s] spent drawing more for the pool, within the method's run
    cloud = context.object

    def draw(count: int, round_: int) -> torch.Tensor:
        assert cloud is not None  # `_initial` sampled on it
        begin = time.perf_counter()
        more = sampler.sample(cloud, count, seed + round_ * ROUND_SEED_STRIDE)
        drawing[0] += time.perf_counter() - begin
        return more

    grow = None
    if initial is None:  # grasps given as `initial` are the whole pool
        constraints = constraint_columns([c.backend for c in hierarchy.spec.criteria])
        limit = int(params.get("pool_max", 0))
        grow = PoolGrowth(draw, int(params["top"]), limit, constraints)
    run = get_method(method).run(evaluate, grasps, params, generator, progress, grow, deadline)
    final, first, history, count = run.final, run.first, run.history, run.evaluations
    done = time.perf_counter()
    order = spaced_order(final.grasps, final.utility, float(params.get("top_spacing", 0.0)))
    final_grasps = final.grasps[order].detach()
    evaluation = hierarchy.evaluate_logits(final.logits[order], weighting)
    timings = {"sampling": sampled - start + drawing[0], **run.timings}
    if "pool" in timings:
        timings["pool"] -= drawing[0]
    timings["optimization"] = done - sampled - sum(run.timings.values())
    drawn = run.first_grasps if run.first_grasps is not None else grasps
    return OptimizationResult(
        method,
        params,
        final_grasps,
        evaluation,
        first,
        tuple(history),
        timings,
        count,
        drawn,
        iterations=len(history) - 1,
        deadline_cut=deadline.cut,
    )


def drawn_count(params: Mapping[str, ParamValue]) -> int:
    """Grasps to draw from q0: the pool when the method has one (at least R), else R."""
    samples, pool = int(params["samples"]), int(params.get("pool", 0))
    return max(pool, samples) if pool > 0 else samples


def _initial(context: Context, initial: Any, sampler: Sampler, n: int, seed: int) -> torch.Tensor:
    if initial is not None:
        return as_grasps(initial)
    if context.object is None:
        raise GraceRuntimeError(
            "the context has no object cloud to sample grasps on; pass "
            "`initial` grasps or build the context with object points"
        )
    return sampler.sample(context.object, n, seed)
