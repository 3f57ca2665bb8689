"""The compiled form of a `.grace` file: levels of criterion nodes with SI parameters.

Plain data, free of torch, so that `gracec check` and `gracec explain` stay quick.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass

from gracelang.lang.ast import Span
from gracelang.lang.diagnostics import Diagnostic
from gracelang.schema.params import ParamValue


@dataclass(frozen=True)
class CriterionNode:
    name: str
    backend: str
    params: Mapping[str, ParamValue]  # SI, defaults filled
    explicit: frozenset[str]  # the parameters written in the source
    path: str
    span: Span


@dataclass(frozen=True)
class Level:
    index: int  # 1 is the most important
    criteria: tuple[CriterionNode, ...]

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
    """What the checks resolved; `Hierarchy` adds evaluation on top of it."""

    name: str
    levels: tuple[Level, ...]
    optimize: OptimizeSpec
    path: str
    warnings: tuple[Diagnostic, ...] = ()

    @property
    def criteria(self) -> tuple[CriterionNode, ...]:
        return tuple(c for level in self.levels for c in level.criteria)

    @property
    def n_levels(self) -> int:
        return len(self.levels)

    @property
    def criterion_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.criteria)

    @property
    def level_of(self) -> tuple[int, ...]:
        """The 0-based level of each criterion, in `criteria` order."""
        return tuple(level.index - 1 for level in self.levels for _ in level.criteria)

    def canonical(self) -> dict:
        """What the hierarchy means, independent of layout, comments and file names."""
        return {
            "levels": [
                [
                    {"name": c.name, "backend": c.backend, "params": dict(sorted(c.params.items()))}
                    for c in level.criteria
                ]
                for level in self.levels
            ],
            "optimize": {
                "method": self.optimize.method,
                "params": dict(sorted(self.optimize.params.items())),
            },
        }

    @property
    def spec_hash(self) -> str:
        """sha256 of the canonical form: equal for files that mean the same."""
        text = json.dumps(self.canonical(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()
