"""Context conditions (`when task = "handover"`): their meaning, and what can be known of them.

A condition tests the situation a grasp is sought in: the task, the target's kind and the names
of its parts. `task = "x"` holds when the task is x, `kind = "x"` when the target is of kind x,
`part = "x"` when the target has a part named x; `and` and `or` combine tests. With no task
given, every `task = ...` test fails (likewise for kind and parts).

Conditions have no negation, so each is monotone in its tests. A situation has one task and one
kind, but any number of parts. Hence a condition can hold at all exactly when it holds for some
choice of one task and one kind among the values it names (or none of them) with every part
present. `Cells` numbers those choices, (T + 1)(K + 1) of them, and gives each condition the bit
mask of the choices where it holds, built test by test (`and` is &, `or` is |): a condition can
hold when its mask is not 0, and two are disjoint when their masks share no bit.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass
from itertools import product
from typing import Any, NamedTuple

from gracelang.lang.printer import quote

SUBJECTS = ("task", "kind", "part")
MAX_TESTS = 32  # distinct values one condition may test; keeps `satisfiable` at 33^2 tries


@dataclass(frozen=True)
class Situation:
    """What conditions test: the task, the target's kind and the names of its parts."""

    task: str | None = None
    kind: str | None = None
    parts: frozenset[str] = frozenset()

    @staticmethod
    def of(context: Any) -> Situation:
        """The situation of a `gracelang.Context`: its task, its object's kind and part names."""
        cloud = getattr(context, "object", None)
        return Situation(
            getattr(context, "task", None),
            getattr(cloud, "kind", None),
            frozenset(getattr(cloud, "part_names", ()) or ()),
        )

    def describe(self) -> str:
        """`task "handover", kind "knife", parts blade, handle`, or `no task, kind or parts`."""
        said = [f"task {quote(self.task)}"] if self.task is not None else []
        said += [f"kind {quote(self.kind)}"] if self.kind is not None else []
        said += [f"parts {', '.join(sorted(self.parts))}"] if self.parts else []
        return ", ".join(said) or "no task, kind or parts"


@dataclass(frozen=True)
class Is:
    """`subject = "value"`; subject is one of `SUBJECTS`."""

    subject: str
    value: str

    def holds(self, situation: Situation) -> bool:
        if self.subject == "task":
            return situation.task == self.value
        if self.subject == "kind":
            return situation.kind == self.value
        return self.value in situation.parts

    def text(self, inner: bool = False) -> str:
        return f"{self.subject} = {quote(self.value)}"

    def data(self) -> Any:
        return {self.subject: self.value}


@dataclass(frozen=True)
class Conjunction:
    """Every term holds (`a and b`)."""

    terms: tuple[Condition, ...]

    def holds(self, situation: Situation) -> bool:
        return all(t.holds(situation) for t in self.terms)

    def text(self, inner: bool = False) -> str:
        return " and ".join(t.text(inner=True) for t in self.terms)

    def data(self) -> Any:
        return {"all": [t.data() for t in self.terms]}


@dataclass(frozen=True)
class Disjunction:
    """Some term holds (`a or b`)."""

    terms: tuple[Condition, ...]

    def holds(self, situation: Situation) -> bool:
        return any(t.holds(situation) for t in self.terms)

    def text(self, inner: bool = False) -> str:
        joined = " or ".join(t.text() for t in self.terms)
        return f"({joined})" if inner else joined

    def data(self) -> Any:
        return {"any": [t.data() for t in self.terms]}


Condition = Is | Conjunction | Disjunction


def holds(condition: Condition | None, situation: Situation) -> bool:
    """Whether `condition` holds in `situation`; no condition always holds."""
    return condition is None or condition.holds(situation)


def conjoin(*conditions: Condition | None) -> Condition | None:
    """All of `conditions` (None where there is none), nested conjunctions flattened."""
    terms: list[Condition] = []
    for c in conditions:
        if isinstance(c, Conjunction):
            terms.extend(c.terms)
        elif c is not None:
            terms.append(c)
    if not terms:
        return None
    return terms[0] if len(terms) == 1 else Conjunction(tuple(dict.fromkeys(terms)))


def tests_of(condition: Condition | None) -> Iterator[Is]:
    """Every test of `condition`, in the order written."""
    if isinstance(condition, Is):
        yield condition
    elif condition is not None:
        for term in condition.terms:
            yield from tests_of(term)


def values_of(condition: Condition | None, subject: str) -> tuple[str, ...]:
    """The distinct values `condition` tests `subject` against, in the order written."""
    return tuple(dict.fromkeys(t.value for t in tests_of(condition) if t.subject == subject))


@dataclass(frozen=True)
class Cells:
    """The choices of one task among `tasks` (or none) and one kind among `kinds` (or none),
    every part present, as bits: bit t·(K + 1) + k for task t and kind k, none last."""

    tasks: tuple[str, ...]
    kinds: tuple[str, ...]

    @staticmethod
    def of(*conditions: Condition | None) -> Cells:
        both = conjoin(*conditions)
        return Cells(values_of(both, "task"), values_of(both, "kind"))

    @property
    def everywhere(self) -> int:
        return (1 << ((len(self.tasks) + 1) * (len(self.kinds) + 1))) - 1

    def mask(self, condition: Condition | None) -> int:
        """The choices where `condition` holds (all of them for no condition)."""
        if condition is None:
            return self.everywhere
        if isinstance(condition, Is):
            return self._test(condition)
        masks = [self.mask(t) for t in condition.terms]
        found = masks[0]
        for m in masks[1:]:
            found = found & m if isinstance(condition, Conjunction) else found | m
        return found

    def _test(self, test: Is) -> int:
        width = len(self.kinds) + 1
        if test.subject == "task":
            if test.value not in self.tasks:
                return 0
            return ((1 << width) - 1) << (self.tasks.index(test.value) * width)
        if test.subject == "kind":
            if test.value not in self.kinds:
                return 0
            column = self.kinds.index(test.value)
            return sum(1 << (t * width + column) for t in range(len(self.tasks) + 1))
        return self.everywhere if test.subject == "part" else 0


def satisfiable(*conditions: Condition | None) -> bool:
    """Whether some situation meets all of `conditions` at once (module doc)."""
    both = conjoin(*conditions)
    return Cells.of(both).mask(both) != 0


def disjoint(a: Condition | None, b: Condition | None) -> bool:
    """Whether no situation meets both `a` and `b`."""
    cells = Cells.of(a, b)
    return cells.mask(a) & cells.mask(b) == 0


def situations(conditions: Iterable[Condition | None], max_parts: int = 4) -> list[Situation]:
    """Situations that tell apart every outcome of `conditions`: each task and kind they name
    (or none of them), with each subset of the parts they name (all of them at once when they
    name more than `max_parts`, to keep the list short)."""
    both = conjoin(*conditions)
    tasks = (*values_of(both, "task"), None)
    kinds = (*values_of(both, "kind"), None)
    parts = values_of(both, "part")
    if len(parts) > max_parts:
        subsets = [frozenset(), frozenset(parts)]
    else:
        subsets = [
            frozenset(p for p, keep in zip(parts, mask, strict=True) if keep)
            for mask in product((False, True), repeat=len(parts))
        ]
    return [Situation(t, k, s) for t, k, s in product(tasks, kinds, subsets)]


class Vocabulary(NamedTuple):
    """The tasks, object kinds and part names a condition may test (data the compiler reads
    from the task table and hands to the checks)."""

    tasks: tuple[str, ...] = ()
    kinds: tuple[str, ...] = ()
    parts: tuple[str, ...] = ()

    def of(self, subject: str) -> tuple[str, ...]:
        return {"task": self.tasks, "kind": self.kinds, "part": self.parts}[subject]


def data_of(condition: Condition | None) -> Mapping[str, Any] | None:
    """Plain JSON data of a condition: `{"task": "x"}`, `{"all": [...]}`, `{"any": [...]}`."""
    return None if condition is None else condition.data()
