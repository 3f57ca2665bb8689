"""The compiled form of a `.grace` file: levels of criterion nodes with SI parameters.

Plain data, free of torch, so that `gracec check` and `gracec explain` stay quick. A spec whose
priorities or criteria carry conditions (`when ...`) is *conditional*: before it evaluates
grasps it is specialized to a situation (`specialize`), which leaves an unconditional spec.

In a situation (the task, the target's kind and its parts), a priority whose condition fails is
removed; so is a criterion whose declaration's condition fails, and a priority left empty. The
priorities that remain keep their order and are numbered 1..N again; requirements whose
conditions fail are removed too. What is left has no conditions: its levels, weights, criterion
order, parameters and thresholds are exactly those of the file one would write by hand for
that situation, so it evaluates (and hashes) the same.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, replace

from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.lang.ast import Span
from gracelang.lang.conditions import Condition, Situation, data_of, holds
from gracelang.lang.diagnostics import Diagnostic
from gracelang.schema.params import ParamValue

DEFAULT_THRESHOLD = 0.5  # a criterion counts as met at p > 0.5 unless its threshold says more


@dataclass(frozen=True)
class CriterionNode:
    name: str
    backend: str
    params: Mapping[str, ParamValue]  # SI, defaults filled
    explicit: frozenset[str]  # the parameters written in the source
    path: str
    span: Span
    threshold: float = DEFAULT_THRESHOLD  # met when p > threshold
    condition: Condition | None = None  # where this use applies (its declaration's `when`)

    def canonical(self) -> dict:
        data: dict = {"name": self.name, "backend": self.backend}
        data["params"] = dict(sorted(self.params.items()))
        if self.threshold != DEFAULT_THRESHOLD:
            data["threshold"] = self.threshold
        if self.condition is not None:
            data["when"] = data_of(self.condition)
        return data


@dataclass(frozen=True)
class Level:
    index: int  # 1 is the most important
    criteria: tuple[CriterionNode, ...]
    condition: Condition | None = None  # where this priority applies (its `when`)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.criteria)


@dataclass(frozen=True)
class OptimizeSpec:
    method: str
    params: Mapping[str, ParamValue]
    explicit: frozenset[str]


@dataclass(frozen=True)
class HierarchySpec:
    """What the checks resolved; `Hierarchy` adds evaluation on top of it.

    `levels` are the priorities as written (a conditional spec may hold two of one number, for
    situations that never meet); `requirements` the criteria every returned grasp must meet,
    outside the ranking. `situation` is set on a spec specialized to one.
    """

    name: str
    levels: tuple[Level, ...]
    optimize: OptimizeSpec
    path: str
    warnings: tuple[Diagnostic, ...] = ()
    requirements: tuple[CriterionNode, ...] = ()
    situation: Situation | None = None

    @property
    def conditional(self) -> bool:
        """Whether a priority, a criterion or a requirement applies only in some situations."""
        return any(
            level.condition is not None or any(c.condition is not None for c in level.criteria)
            for level in self.levels
        ) or any(r.condition is not None for r in self.requirements)

    @property
    def criteria(self) -> tuple[CriterionNode, ...]:
        """The ranked criteria, level by level (of a conditional spec: every use as written)."""
        return tuple(c for level in self.levels for c in level.criteria)

    @property
    def columns(self) -> tuple[CriterionNode, ...]:
        """What is evaluated, in the order of the logits' columns: the ranked criteria, then
        the requirements."""
        return self.criteria + self.requirements

    @property
    def n_levels(self) -> int:
        """The number of priorities (of a conditional spec: of distinct priority numbers, the
        most a specialization can have)."""
        return len({level.index for level in self.levels})

    @property
    def criterion_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.criteria)

    @property
    def requirement_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.requirements)

    @property
    def level_of(self) -> tuple[int, ...]:
        """The 0-based level of each criterion, in `criteria` order."""
        return tuple(level.index - 1 for level in self.levels for _ in level.criteria)

    @property
    def thresholds(self) -> tuple[float, ...]:
        """The threshold of each column (`columns` order)."""
        return tuple(c.threshold for c in self.columns)

    def specialize(self, situation: Situation) -> HierarchySpec:
        """This spec in `situation`: see `specialize`."""
        return specialize(self, situation)

    def canonical(self) -> dict:
        """What the hierarchy means, independent of layout, comments and file names.

        An unconditional spec lists its `levels` (each a list of criteria); a conditional one
        its `priorities` as written, each with its number and condition.
        """
        data: dict = {}
        if self.conditional:
            data["priorities"] = [
                {
                    "priority": level.index,
                    **({"when": data_of(level.condition)} if level.condition else {}),
                    "criteria": [c.canonical() for c in level.criteria],
                }
                for level in self.levels
            ]
        else:
            data["levels"] = [[c.canonical() for c in level.criteria] for level in self.levels]
        if self.requirements:
            data["requirements"] = [r.canonical() for r in self.requirements]
        data["optimize"] = {
            "method": self.optimize.method,
            "params": dict(sorted(self.optimize.params.items())),
        }
        return data

    @property
    def spec_hash(self) -> str:
        """sha256 of the canonical form: equal for files that mean the same."""
        text = json.dumps(self.canonical(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


class SpecializationNeeded(GraceError):
    """A conditional spec was asked to evaluate, which only a specialized one can: call
    `specialize` (or `Hierarchy.specialize(context)`) first."""

    def __init__(self, spec: HierarchySpec, what: str) -> None:
        self.spec, self.what = spec, what
        super().__init__(
            f"hierarchy '{spec.name}' has conditions (when ...): specialize it to a situation "
            f"before asking for {what}, e.g. hierarchy.specialize(context)"
        )


class EmptySpecialization(GraceRuntimeError):
    """No priority of the hierarchy applies in the situation; `situation` says which."""

    def __init__(self, spec: HierarchySpec, situation: Situation) -> None:
        self.spec, self.situation = spec, situation
        super().__init__(
            f"no priority of hierarchy '{spec.name}' ({spec.path}) applies with "
            f"{situation.describe()}; add a priority without 'when', or one for this situation"
        )


def _applying(nodes: tuple[CriterionNode, ...], situation: Situation) -> tuple[CriterionNode, ...]:
    return tuple(replace(n, condition=None) for n in nodes if holds(n.condition, situation))


def specialize(spec: HierarchySpec, situation: Situation) -> HierarchySpec:
    """The unconditional spec of `spec` in `situation`; `spec` itself when it has no conditions.

    Raises `EmptySpecialization` when no priority applies.
    """
    if not spec.conditional:
        return spec
    kept: list[tuple[CriterionNode, ...]] = []
    for level in sorted(spec.levels, key=lambda level: level.index):  # stable: source order
        if holds(level.condition, situation) and (nodes := _applying(level.criteria, situation)):
            kept.append(nodes)
    if not kept:
        raise EmptySpecialization(spec, situation)
    levels = tuple(Level(index, nodes) for index, nodes in enumerate(kept, start=1))
    requirements = _applying(spec.requirements, situation)
    return replace(spec, levels=levels, requirements=requirements, situation=situation)
