"""`Hierarchy`: a compiled `.grace` file that evaluates batches of grasps."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.compiler.ir import DEFAULT_THRESHOLD, HierarchySpec, SpecializationNeeded
from gracelang.compiler.parallel import criteria_in_parallel
from gracelang.errors import BackendError
from gracelang.lang.conditions import Situation

if TYPE_CHECKING:
    from gracelang.context import Context
    from gracelang.criteria.base import Criterion
    from gracelang.criteria.registry import Registry


class _Backends:
    """Criterion objects and their measured costs by criterion name, shared by a hierarchy and
    its specializations (so a backend loads its weights or robot model once)."""

    def __init__(self) -> None:
        self.instances: dict[str, Criterion] = {}
        self.costs: dict[str, float] = {}  # [s] per criterion call, a running average


class Hierarchy:
    """Levels of criteria and the utility over them (docs/language.md, "Meaning").

    Backends are created on first evaluation, so compiling never needs Pinocchio or weights. A
    hierarchy with conditions (`when ...`) evaluates through its specialization to the
    context's situation (`specialize`), made once per situation.
    """

    def __init__(
        self,
        spec: HierarchySpec,
        registry: Registry | None = None,
        *,
        _shared: _Backends | None = None,
    ) -> None:
        self.spec = spec
        self._registry = registry
        self._shared = _shared or _Backends()
        self._costs = self._shared.costs
        self._instances: dict[str, Criterion] | None = None
        self._specialized: dict[Situation, Hierarchy] = {}

    def __getattr__(self, name: str) -> Any:  # name, levels, criteria, spec_hash, ...
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.spec, name)

    def __repr__(self) -> str:
        levels = " > ".join(" & ".join(level.names) for level in self.spec.levels)
        if self.spec.requirements:
            levels += "; requires " + " & ".join(self.spec.requirement_names)
        when = " (conditional)" if self.spec.conditional else ""
        return f"Hierarchy({self.spec.name!r}: {levels}{when})"

    def specialize(self, where: Context | Situation) -> Hierarchy:
        """This hierarchy in the situation of a context (its task, its object's kind and part
        names) or in a given `Situation`: itself when it has no conditions, else the hierarchy
        of `HierarchySpec.specialize`, made once per situation. Raises
        `gracelang.compiler.ir.EmptySpecialization` when no priority applies there."""
        if not self.spec.conditional:
            return self
        situation = where if isinstance(where, Situation) else Situation.of(where)
        found = self._specialized.get(situation)
        if found is None:
            spec = self.spec.specialize(situation)
            found = Hierarchy(spec, self._registry, _shared=self._shared)
            self._specialized[situation] = found
        return found

    def backends(self) -> dict[str, Criterion]:
        """The criterion objects of the columns (ranked criteria, then requirements), by
        criterion name, created once."""
        if self._instances is None:
            from gracelang.criteria.registry import REGISTRY

            registry = self._registry or REGISTRY
            made = self._shared.instances
            for c in self.spec.columns:
                if c.name not in made:
                    made[c.name] = registry.create(c.backend, **c.params)
            self._instances = {c.name: made[c.name] for c in self.spec.columns}
        return self._instances

    def logits(self, T_world_grasp: Any, context: Context) -> torch.Tensor:
        """(B, C + R) logits of every criterion, then of every requirement (`spec.columns`);
        of the specialization to `context` when the hierarchy has conditions.

        Without gradients the criteria run on this thread and one helper thread
        (`criteria_in_parallel`): their torch operations and the compiled kernels release the
        GIL, so two overlap on two cores. The lanes are balanced by each criterion's measured
        CPU time per call (a running average), so that they end together. Where the grasps
        require a gradient the criteria run here one after another: autograd orders a backward
        pass by counters kept per thread, so graphs built on two threads (sharing the arm's IK
        solution) would sum their gradients in an order that depends on what each thread ran
        before, and the same request would give grasps differing in the last bits.
        """
        if self.spec.conditional:
            return self.specialize(context).logits(T_world_grasp, context)
        grasps = as_grasps(T_world_grasp)
        backends = self.backends()
        calls = [self._timed(name, b, grasps, context) for name, b in backends.items()]
        if torch.is_grad_enabled() and grasps.requires_grad:
            outputs = [call() for call in calls]
        else:
            outputs = criteria_in_parallel(calls, [self._costs.get(name, 0.0) for name in backends])
        columns = []
        for (name, backend), out in zip(backends.items(), outputs, strict=True):
            if out.shape != (grasps.shape[0],):
                raise BackendError(
                    backend.name,
                    f"returned logits of shape {tuple(out.shape)}, "
                    f"expected ({grasps.shape[0]},) for '{name}'",
                )
            if torch.isnan(out).any():
                raise BackendError(backend.name, f"returned NaN logits for '{name}'")
            columns.append(out.to(torch.float64))
        return torch.stack(columns, dim=-1)

    def _timed(
        self, name: str, backend: Criterion, grasps: torch.Tensor, context: Context
    ) -> Callable[[], torch.Tensor]:
        """`backend.logits(grasps, context)`, recording its thread's CPU time in `_costs`."""

        def call() -> torch.Tensor:
            start = time.thread_time()
            out = backend.logits(grasps, context)
            spent = time.thread_time() - start
            self._costs[name] = 0.7 * self._costs.get(name, spent) + 0.3 * spent
            return out

        return call

    def evaluate(
        self, T_world_grasp: Any, context: Context, weighting: str | None = None
    ) -> Evaluation:
        """Evaluation of grasps in `context` (of its specialization, with conditions)."""
        if self.spec.conditional:
            return self.specialize(context).evaluate(T_world_grasp, context, weighting)
        return self.evaluate_logits(self.logits(T_world_grasp, context), weighting)

    def evaluate_logits(self, logits: Any, weighting: str | None = None) -> Evaluation:
        """Evaluation from given logits (B, C + R), e.g. criteria computed elsewhere; the
        hierarchy must be unconditional (or specialized: `specialize`)."""
        if self.spec.conditional:
            raise SpecializationNeeded(self.spec, "an evaluation of logits")
        logits = torch.as_tensor(logits, dtype=torch.float64)
        columns = self.spec.columns
        if logits.ndim != 2 or logits.shape[1] != len(columns):
            raise ValueError(
                f"logits must have shape (B, {len(columns)}) for criteria "
                f"{self.spec.criterion_names}"
                + (
                    f" and requirements {self.spec.requirement_names}"
                    if self.spec.requirements
                    else ""
                )
                + f", got {tuple(logits.shape)}"
            )
        if weighting is None:
            weighting = str(self.spec.optimize.params.get("lower_bound", "uniform"))
        thresholds = self.spec.thresholds
        return Evaluation(
            self.spec.criterion_names,
            logits,
            self.spec.level_of,
            self.spec.n_levels,
            weighting,
            thresholds if any(t != DEFAULT_THRESHOLD for t in thresholds) else (),
            self.spec.requirement_names,
        )

    def utility(self, T_world_grasp: Any, context: Context) -> torch.Tensor:
        """(B,) U(g)."""
        return self.evaluate(T_world_grasp, context).utility

    def lower_bound(
        self, T_world_grasp: Any, context: Context, weighting: str | None = None
    ) -> torch.Tensor:
        """(B,) L(g)."""
        return self.evaluate(T_world_grasp, context, weighting).lower_bound

    def explain(self, T_world_grasp: Any, context: Context) -> str:
        evaluation = self.evaluate(T_world_grasp, context)
        return "\n".join(evaluation.explain(i) for i in range(evaluation.logits.shape[0]))


def as_grasps(T_world_grasp: Any) -> torch.Tensor:
    """(B, 4, 4) float64 tensor from a tensor or array of one or many grasps."""
    if isinstance(T_world_grasp, torch.Tensor):
        grasps = T_world_grasp.to(torch.float64)
    else:
        grasps = torch.as_tensor(np.asarray(T_world_grasp, dtype=np.float64))
    if grasps.ndim == 2:
        grasps = grasps.unsqueeze(0)
    if grasps.ndim != 3 or grasps.shape[1:] != (4, 4):
        raise ValueError(f"grasps must have shape (B, 4, 4), got {tuple(grasps.shape)}")
    return grasps
