"""`Hierarchy`: a compiled `.grace` file that evaluates batches of grasps."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.compiler.ir import HierarchySpec
from gracelang.compiler.parallel import criteria_in_parallel
from gracelang.errors import BackendError

if TYPE_CHECKING:
    from gracelang.context import Context
    from gracelang.criteria.base import Criterion
    from gracelang.criteria.registry import Registry


class Hierarchy:
    """Levels of criteria and the utility over them (DESIGN.md §1).

    Backends are created on first evaluation, so compiling never needs Pinocchio or weights.
    """

    def __init__(self, spec: HierarchySpec, registry: Registry | None = None) -> None:
        self.spec = spec
        self._registry = registry
        self._instances: dict[str, Criterion] | None = None
        self._costs: dict[str, float] = {}  # [s] per criterion call, a running average

    def __getattr__(self, name: str) -> Any:  # name, levels, criteria, spec_hash, ...
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self.spec, name)

    def __repr__(self) -> str:
        levels = " > ".join(" & ".join(level.names) for level in self.spec.levels)
        return f"Hierarchy({self.spec.name!r}: {levels})"

    def backends(self) -> dict[str, Criterion]:
        """The criterion objects, by criterion name, created once."""
        if self._instances is None:
            from gracelang.criteria.registry import REGISTRY

            registry = self._registry or REGISTRY
            self._instances = {
                c.name: registry.create(c.backend, **c.params) for c in self.spec.criteria
            }
        return self._instances

    def logits(self, T_world_grasp: Any, context: Context) -> torch.Tensor:
        """(B, C) logits of every criterion, in `criteria` order.

        The criteria run on this thread and one helper thread (`criteria_in_parallel`): their
        torch operations and the compiled kernels release the GIL, which on this project's
        2-core machine cut GRaCE-OPT's wall time by about 15 %. The lanes are balanced by each
        criterion's measured CPU time per call (a running average), so that they end together.
        """
        grasps = as_grasps(T_world_grasp)
        backends = self.backends()
        outputs = criteria_in_parallel(
            [self._timed(name, b, grasps, context) for name, b in backends.items()],
            [self._costs.get(name, 0.0) for name in backends],
        )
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
        return self.evaluate_logits(self.logits(T_world_grasp, context), weighting)

    def evaluate_logits(self, logits: Any, weighting: str | None = None) -> Evaluation:
        """Evaluation from given logits (B, C), e.g. criteria computed elsewhere."""
        logits = torch.as_tensor(logits, dtype=torch.float64)
        if logits.ndim != 2 or logits.shape[1] != len(self.spec.criteria):
            raise ValueError(
                f"logits must have shape (B, {len(self.spec.criteria)}) for "
                f"criteria {self.spec.criterion_names}, got {tuple(logits.shape)}"
            )
        if weighting is None:
            weighting = str(self.spec.optimize.params.get("lower_bound", "uniform"))
        return Evaluation(
            self.spec.criterion_names, logits, self.spec.level_of, self.spec.n_levels, weighting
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
