"""The warm state of `gracec serve` and its answer to one checked request (no transport here).

A robot that asks for grasps again and again should not pay the imports, the backends' loading
(kernels, the stability network) and the perception of its scene on every call. The service
keeps compiled hierarchies (by the hash of their rules text), perceived scenes and clouds
(with the criteria's per-context caches: sphere trees, grouped part points, stability
features) in small LRU caches; what the criteria learn while solving (IK warm starts) lasts one
request, so the same request and seed give the same grasps whatever came before. A scene is
perceived by the pipeline's own perception stage; the answer holds the ranked grasps, their
probabilities and levels as `gracelang.optimize` returns them, for each context of a batch,
and, when asked (`trajectories`), the arm motion of the best grasps: planned and timed in the
scene's world as the simulated executor would run it (`sim.plan_grasp`), for a real arm.
The service's caps (`limits.py`) bound what a request may ask for. Format: docs/service.md.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.service.limits import Limits
from gracelang.service.requests import (
    CloudSpec,
    GraspRequest,
    RequestError,
    SceneSpec,
    context_key,
    parse_request,
)

if TYPE_CHECKING:
    from gracelang.compiler.hierarchy import Hierarchy
    from gracelang.context import Context

CACHED_HIERARCHIES = 16
CACHED_CONTEXTS = 4  # a perceived scene with its criteria caches is ~10-50 MB
# `Context.cache` entries that hold what earlier calls solved (IK warm starts, freed-arm
# solutions): they steer later solves (gracelang/criteria/execution/warm_start.py), so each
# request starts without them; tests/service checks the names against the criteria's
LEARNED = ("execution.reach/warm_start", "execution.free_arm/solutions")


class _LRU(OrderedDict):
    def __init__(self, size: int, evicted: Callable[[Any], None] | None = None) -> None:
        super().__init__()
        self.size = size
        self.evicted = evicted  # called with each value pushed out

    def get_or_make(self, key: Any, make: Callable[[], Any]) -> tuple[Any, bool]:
        """The cached value (and True), or a new one made now (and False)."""
        if key in self:
            self.move_to_end(key)
            return self[key], True
        value = make()
        self[key] = value
        while len(self) > self.size:
            _, old = self.popitem(last=False)
            if self.evicted is not None:
                self.evicted(old)
        return value, False


class GraspService:
    """The warm state and the answer to one checked request (no transport here)."""

    def __init__(self, rules_dir: str | Path, limits: Limits | None = None) -> None:
        self.root = Path(rules_dir).resolve()
        if not self.root.is_dir():
            raise RequestError(f"the rules folder {rules_dir} is not a folder")
        self.limits = limits or Limits()
        self.hierarchies = _LRU(CACHED_HIERARCHIES)
        self.contexts = _LRU(CACHED_CONTEXTS)
        self.worlds = _LRU(CACHED_CONTEXTS, lambda world: world.close())  # to plan motions in

    def answer(self, body: Any, started: float | None = None) -> dict[str, Any]:
        """The response for a decoded JSON body; raises GraceError subclasses on bad input.
        A `deadline` counts from `started` (a `time.perf_counter()` value; default: now)."""
        from gracelang.optim import resolve_params

        start = time.perf_counter() if started is None else started
        request = parse_request(body, self.root, self.limits.batch, self.limits.trajectories)
        hierarchy, warm_rules = self.hierarchies.get_or_make(
            request.rules.key, lambda: self._compile(request)
        )
        method, params = resolve_params(hierarchy, request.method, request.overrides)
        self.limits.check(params)
        budget, n = float(params.get("deadline", 0.0)), len(request.contexts)
        results, warm_contexts = [], []
        for i, spec in enumerate(request.contexts):
            context, warm = self.contexts.get_or_make(
                context_key(spec), partial(self._context, spec)
            )
            warm_contexts.append(warm)
            overrides = dict(request.overrides)
            slot_start = start + budget * i / n  # a batch shares the budget in equal slots
            if budget > 0:
                overrides["deadline"] = budget / n
                _in_time(budget / n, time.perf_counter() - slot_start)
            results.append(self._optimize(hierarchy, context, method, overrides, slot_start))
            if request.trajectories:
                assert isinstance(spec, SceneSpec)  # parse_request allows scenes only
                results[-1].update(self._motions(spec, hierarchy, context, results[-1], request))
        head = {"ok": True, "hierarchy": hierarchy.name, "spec_hash": hierarchy.spec_hash}
        cached = {"rules": warm_rules, "context": all(warm_contexts)}
        if request.batch:
            out = {**head, "method": method, "results": results, "cached": cached}
            out["timings"] = {"request": time.perf_counter() - start}
            return out
        out = {**head, **results[0], "cached": cached}
        out["timings"] = {**out["timings"], "request": time.perf_counter() - start}
        return out

    def _optimize(
        self,
        hierarchy: Hierarchy,
        context: Context,
        method: str,
        overrides: dict[str, Any],
        started: float,
    ) -> dict[str, Any]:
        """One context's answer, from what it learnt of no earlier request (`_fresh`)."""
        from gracelang.optim import optimize

        result = optimize(hierarchy, _fresh(context), method, started=started, **overrides)
        return {
            "method": result.method,
            "params": dict(result.params),
            "criteria": list(result.evaluation.criteria),
            "grasps": result.grasps.detach().numpy().tolist(),
            "utility": result.utility.tolist(),
            "level_satisfied": result.level_satisfied.tolist(),
            "level_probabilities": result.evaluation.level_probabilities.detach().tolist(),
            "probabilities": {k: v.tolist() for k, v in result.probabilities.items()},
            "iterations": result.iterations,
            "deadline_cut": result.deadline_cut,
            "timings": dict(result.timings),
        }

    def _motions(
        self,
        spec: SceneSpec,
        hierarchy: Hierarchy,
        context: Context,
        result: dict[str, Any],
        request: GraspRequest,
    ) -> dict[str, Any]:
        """`trajectories`: the best grasps' motions (gracelang.trajectory records) or why a
        grasp has none, in rank order, seeded as a run seeds its trials (seed + rank - 1)."""
        import torch

        from gracelang import sim
        from gracelang.runner.arm_hints import pregrasp_hints

        start = time.perf_counter()
        world, _ = self.worlds.get_or_make(
            (spec.scene, spec.robot), lambda: sim.build_world(spec.scene, robot=spec.robot)
        )
        target = spec.target or world.scene.target
        grasps = torch.tensor(result["grasps"][: request.trajectories], dtype=torch.float64)
        judged = pregrasp_hints(hierarchy, context)
        hints = judged(grasps) if judged is not None and len(grasps) else [None] * len(grasps)
        seed = int(request.overrides.get("seed") or 0)
        motions = []
        for i, (T, hint) in enumerate(zip(grasps.numpy(), hints, strict=True)):
            planned = sim.plan_grasp(world, T, target, seed=seed + i, q_pre_hint=hint)
            entry: dict[str, Any] = {"rank": i + 1}
            if planned.trajectory is None:
                entry["failure"] = {"category": planned.category, "detail": planned.detail}
            else:
                entry["trajectory"] = planned.trajectory.to_json()
            motions.append(entry)
        timings = {**result["timings"], "trajectories": time.perf_counter() - start}
        return {"trajectories": motions, "timings": timings}

    def _compile(self, request: GraspRequest) -> Hierarchy:
        from gracelang.compiler import compile_source

        rules = request.rules
        return compile_source(rules.text, rules.shown, rules.base_dir)

    def _context(self, spec: CloudSpec | SceneSpec) -> Context:
        from gracelang.context import Context

        if isinstance(spec, CloudSpec):
            mask = spec.target_mask
            labels = None if spec.part_labels is None else spec.part_labels[mask]
            return Context.from_arrays(
                spec.points[mask],
                object_normals=None if spec.normals is None else spec.normals[mask],
                part_labels=labels,
                part_names=spec.part_names,
                object_kind=spec.object_kind,
                environment_points=spec.points[~mask],
                T_world_base=spec.T_world_base,
                task=spec.task,
                robot=spec.robot,
            )
        from gracelang import sim
        from gracelang.runner.display import Display
        from gracelang.runner.stages import perceive_scene

        with sim.build_world(spec.scene, robot=spec.robot) as world:
            target = spec.target or world.scene.target
            if target not in world.objects:
                raise RequestError(f"scene {world.scene.name!r} has no object {target!r}")
            return perceive_scene(Display(quiet=True), world, target, robot=spec.robot).context


def _in_time(budget: float, elapsed: float) -> None:
    """A `DeadlineError` when reading the request and perceiving its context used the budget."""
    if elapsed > budget:
        from gracelang.optim.deadline import DeadlineError

        raise DeadlineError(budget, elapsed, "reading the request and perceiving its context")


def _fresh(context: Context) -> Context:
    """The warm context without what the criteria learnt from earlier requests (`LEARNED`), so
    that an answer depends on the request alone, whichever requests came before it and on
    whichever worker: the caches derived from the context itself (sphere trees, part points,
    stability features) are kept."""
    for key in LEARNED:
        context.cache.pop(key, None)
    return context
