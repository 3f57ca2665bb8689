"""The warm state of `gracec serve` and its answer to one checked request (no transport here).

A robot that asks for grasps again and again should not pay the imports, the backends' loading
(kernels, the stability network) and the perception of its scene on every call. The service
keeps compiled hierarchies (by the hash of their rules text), perceived scenes and clouds
(with the criteria's per-context caches: sphere trees, grouped part points, IK warm starts) in
small LRU caches. A scene is perceived by the pipeline's own perception stage; the answer holds
the ranked grasps, their probabilities and levels as `gracelang.optimize` returns them. Format:
docs/service.md.
"""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.service.requests import (
    CloudSpec,
    GraspRequest,
    RequestError,
    SceneSpec,
    parse_request,
)

if TYPE_CHECKING:
    from gracelang.compiler.hierarchy import Hierarchy
    from gracelang.context import Context

CACHED_HIERARCHIES = 16
CACHED_CONTEXTS = 4  # a perceived scene with its criteria caches is ~10-50 MB


class _LRU(OrderedDict):
    def __init__(self, size: int) -> None:
        super().__init__()
        self.size = size

    def get_or_make(self, key: Any, make: Callable[[], Any]) -> tuple[Any, bool]:
        """The cached value (and True), or a new one made now (and False)."""
        if key in self:
            self.move_to_end(key)
            return self[key], True
        value = make()
        self[key] = value
        while len(self) > self.size:
            self.popitem(last=False)
        return value, False


class GraspService:
    """The warm state and the answer to one checked request (no transport here)."""

    def __init__(self, rules_dir: str | Path) -> None:
        self.root = Path(rules_dir).resolve()
        if not self.root.is_dir():
            raise RequestError(f"the rules folder {rules_dir} is not a folder")
        self.hierarchies = _LRU(CACHED_HIERARCHIES)
        self.contexts = _LRU(CACHED_CONTEXTS)

    def answer(self, body: Any) -> dict[str, Any]:
        """The response for a decoded JSON body; raises GraceError subclasses on bad input."""
        from gracelang.optim import optimize

        start = time.perf_counter()
        request = parse_request(body, self.root)
        hierarchy, warm_rules = self.hierarchies.get_or_make(
            request.rules.key, lambda: self._compile(request)
        )
        method, overrides = self._overrides(hierarchy, request)
        context, warm_context = self.contexts.get_or_make(
            request.context.key if isinstance(request.context, CloudSpec) else request.context,
            lambda: self._context(request.context),
        )
        result = optimize(hierarchy, context, method, **overrides)
        return {
            "ok": True,
            "hierarchy": hierarchy.name,
            "spec_hash": hierarchy.spec_hash,
            "method": result.method,
            "params": dict(result.params),
            "criteria": list(result.evaluation.criteria),
            "grasps": result.grasps.detach().numpy().tolist(),
            "utility": result.utility.tolist(),
            "level_satisfied": result.level_satisfied.tolist(),
            "level_probabilities": result.evaluation.level_probabilities.detach().tolist(),
            "probabilities": {k: v.tolist() for k, v in result.probabilities.items()},
            "cached": {"rules": warm_rules, "context": warm_context},
            "timings": {**result.timings, "request": time.perf_counter() - start},
        }

    def _compile(self, request: GraspRequest) -> Hierarchy:
        from gracelang.compiler import compile_source

        rules = request.rules
        return compile_source(rules.text, rules.shown, rules.base_dir)

    def _overrides(self, hierarchy: Hierarchy, request: GraspRequest) -> tuple[str, dict[str, Any]]:
        """The method and the request's overrides, checked as the command line's flags are
        (`resolve_params`: `check_values` against the method's schema)."""
        from gracelang.optim import resolve_params

        method, _ = resolve_params(hierarchy, request.method, request.overrides)
        return method, request.overrides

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
            )
        from gracelang import sim
        from gracelang.runner.display import Display
        from gracelang.runner.stages import perceive_scene

        with sim.build_world(spec.scene) as world:
            target = spec.target or world.scene.target
            if target not in world.objects:
                raise RequestError(f"scene {world.scene.name!r} has no object {target!r}")
            return perceive_scene(Display(quiet=True), world, target).context
