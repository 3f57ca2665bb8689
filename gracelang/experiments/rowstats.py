"""Small helpers shared by the tables and plots: statistics over rows, grouping, markdown tables."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from gracelang.experiments.trial import FAILED, TrialRow


@dataclass(frozen=True)
class Stat:
    mean: float
    std: float  # sample standard deviation (0 for one value)
    n: int

    def __str__(self) -> str:
        if self.n == 0:
            return "–"
        return f"{self.mean:.2f} ± {self.std:.2f}"


def stat(values: Iterable[float]) -> Stat:
    xs = [float(v) for v in values]
    if not xs:
        return Stat(math.nan, math.nan, 0)
    mean = sum(xs) / len(xs)
    var = sum((x - mean) ** 2 for x in xs) / (len(xs) - 1) if len(xs) > 1 else 0.0
    return Stat(mean, math.sqrt(var), len(xs))


def ok_rows(rows: Iterable[TrialRow]) -> list[TrialRow]:
    return [r for r in rows if r.status != FAILED]


def by(rows: Iterable[TrialRow], key: Callable[[TrialRow], object]) -> dict[object, list[TrialRow]]:
    groups: dict[object, list[TrialRow]] = defaultdict(list)
    for r in rows:
        groups[key(r)].append(r)
    return groups


def md_table(header: Sequence[str], body: Iterable[Sequence[object]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in body]
    return "\n".join(lines)


def scene_objects(rows: Iterable[TrialRow]) -> list[tuple[str, str]]:
    """(scene, target) pairs in order of first appearance."""
    return list(dict.fromkeys((r.scene, r.target) for r in rows))


def top_mean(row: TrialRow, criterion: str) -> float | None:
    """Mean probability of `criterion` over a run's top-k grasps (Table V's figure)."""
    values = [g.probabilities[criterion] for g in row.grasps if criterion in g.probabilities]
    return sum(values) / len(values) if values else None
