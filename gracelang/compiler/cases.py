"""The cases of a conditional hierarchy: the distinct hierarchies its situations specialize to,
and each case's situations described in the terms of the conditions (for `gracec explain`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from gracelang.compiler.ir import EmptySpecialization, HierarchySpec
from gracelang.lang.conditions import Condition, Situation, conjoin, quote, situations, values_of


@dataclass(frozen=True)
class Case:
    """The situations in which a conditional spec specializes to the same hierarchy."""

    situations: tuple[Situation, ...]
    spec: HierarchySpec | None  # None: no priority applies there
    otherwise: bool  # the case of a situation that none of the conditions names


def conditions_of(spec: HierarchySpec) -> list[Condition | None]:
    found: list[Condition | None] = [level.condition for level in spec.levels]
    found += [c.condition for c in spec.columns]
    return found


def cases(spec: HierarchySpec) -> list[Case]:
    """The distinct specializations of `spec` over the situations its conditions tell apart,
    the case of none of them last."""
    groups: dict[str, list[Situation]] = {}
    specs: dict[str, HierarchySpec | None] = {}
    for situation in situations(conditions_of(spec)):
        try:
            special: HierarchySpec | None = spec.specialize(situation)
        except EmptySpecialization:
            special = None
        key = special.spec_hash if special is not None else ""
        groups.setdefault(key, []).append(situation)
        specs[key] = special
    nowhere = Situation()
    found = [Case(tuple(g), specs[k], nowhere in g) for k, g in groups.items()]
    return sorted(found, key=lambda c: c.otherwise)


@dataclass(frozen=True)
class _Dimension:
    """One thing the conditions tell apart: the task, the kind, or whether a part is there."""

    subject: str  # "task", "kind" or "part"
    options: tuple  # the values a situation may take: names (or None), or True / False
    part: str = ""

    def of(self, situation: Situation) -> object:
        if self.subject == "part":
            return self.part in situation.parts
        return situation.task if self.subject == "task" else situation.kind

    def option(self, value: object) -> str:
        if self.subject == "part":
            return f"{'with' if value else 'without'} part {quote(self.part)}"
        return f"another {self.subject} or none" if value is None else quote(str(value))

    def said(self, values: tuple) -> str:
        if self.subject == "part":
            return self.option(values[0])
        return f"{self.subject} " + " or ".join(self.option(v) for v in values)


def _dimensions(conditions: list[Condition | None]) -> list[_Dimension]:
    every = conjoin(*conditions)
    found = [
        _Dimension(subject, (*values, None))
        for subject in ("task", "kind")
        if (values := values_of(every, subject))
    ]
    return found + [_Dimension("part", (True, False), p) for p in values_of(every, "part")]


def describe(group: tuple[Situation, ...], conditions: list[Condition | None]) -> str:
    """The situations of a case in the terms of the conditions: `task "handover", kind "knife"
    or "scissors"` where they are all combinations of some values, else listed."""
    dimensions = _dimensions(conditions)
    points = [tuple(d.of(s) for d in dimensions) for s in group]
    seen = [tuple(dict.fromkeys(p[k] for p in points)) for k in range(len(dimensions))]
    if math.prod(len(values) for values in seen) != len(set(points)):
        listed = [
            ", ".join(d.said((v,)) for d, v in zip(dimensions, p, strict=True)) for p in points[:4]
        ]
        return "; ".join(listed) + (f"; and {len(points) - 4} more" if len(points) > 4 else "")
    said = [
        d.said(values)
        for d, values in zip(dimensions, seen, strict=True)
        if len(values) < len(d.options)  # any value: not a distinction of this case
    ]
    return ", ".join(said) or "always"
