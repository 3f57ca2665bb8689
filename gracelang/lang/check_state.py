"""What the semantic checks share: the program, the lookups, the sink and what earlier checks
resolved for the later ones (and for lowering)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import NamedTuple

from gracelang.lang import ast
from gracelang.lang.conditions import (
    Cells,
    Condition,
    Conjunction,
    Disjunction,
    Is,
    Vocabulary,
    conjoin,
    values_of,
)
from gracelang.lang.diagnostics import DiagnosticSink
from gracelang.lang.loader import Program
from gracelang.lang.values import ResolvedArguments
from gracelang.schema.params import SchemaLookup


@dataclass(frozen=True)
class Declared:
    decl: ast.CriterionDecl
    path: str


class Use(NamedTuple):
    """One place a criterion is named: in a priority (its number) or in a `require` (None)."""

    name: ast.Name
    level: int | None
    condition: Condition | None  # where it applies: the priority's or require's and its own
    cells: int  # the same, as `CheckState.mask`s

    @property
    def place(self) -> str:
        return "a requirement" if self.level is None else f"priority {self.level}"


@dataclass
class CheckState:
    program: Program
    backends: SchemaLookup
    optimizers: SchemaLookup
    sink: DiagnosticSink
    vocabulary: Vocabulary = field(default_factory=Vocabulary)
    criteria: dict[str, Declared] = field(default_factory=dict)
    arguments: dict[str, ResolvedArguments] = field(default_factory=dict)
    levels: dict[int, list[ast.PriorityDecl]] = field(default_factory=dict)
    optimize: tuple[ast.OptimizeDecl, ResolvedArguments] | None = None
    invalid: set[int] = field(default_factory=set)  # ids of conditions not reasoned about
    conditions: list[ast.Condition] = field(default_factory=list)  # every one, checked or not
    _cells: Cells | None = None
    _masks: dict[int, int] = field(default_factory=dict)

    @property
    def path(self) -> str:
        return self.program.main.path

    def items(self, kind: type) -> list:
        return self.program.main.of_type(kind)

    def plain(self, condition: ast.Condition | None) -> Condition | None:
        """The condition as data (`gracelang.lang.conditions`), None for none."""
        if condition is None:
            return None
        if isinstance(condition, ast.Equals):
            return Is(condition.subject.text, condition.value.value)
        terms = tuple(self.plain(t) for t in condition.terms)
        kind = Conjunction if isinstance(condition, ast.AllOf) else Disjunction
        return kind(tuple(t for t in terms if t is not None))

    def mask(self, condition: ast.Condition | None) -> int:
        """Where `condition` holds, as bits of the file's `Cells`: the tasks and kinds of the
        vocabulary and of every condition that is reasoned about (not `invalid`)."""
        if self._cells is None:
            every = conjoin(*(self.plain(c) for c in self.conditions if id(c) not in self.invalid))
            tasks = dict.fromkeys((*self.vocabulary.tasks, *values_of(every, "task")))
            kinds = dict.fromkeys((*self.vocabulary.kinds, *values_of(every, "kind")))
            self._cells = Cells(tuple(tasks), tuple(kinds))
        if condition is None:
            return self._cells.everywhere
        found = self._masks.get(id(condition))
        if found is None:
            found = self._masks[id(condition)] = self._cells.mask(self.plain(condition))
        return found

    def analysable(self, *conditions: ast.Condition | None) -> bool:
        """Whether the conditions are free of errors, so that reasoning about them is sound."""
        return not any(id(c) in self.invalid for c in conditions if c is not None)

    def declaration_condition(self, name: str) -> ast.Condition | None:
        declared = self.criteria.get(name)
        return declared.decl.condition if declared is not None else None

    def uses(self) -> Iterator[tuple[ast.Member, int | None, ast.Condition | None]]:
        """Every criterion named in a priority or a `require`, with the priority's number (None
        for a requirement) and the condition of that statement, in source order."""
        for item in self.program.main.items:
            if isinstance(item, ast.PriorityDecl):
                for member in item.members:
                    yield member, item.level, item.condition
            elif isinstance(item, ast.RequireDecl):
                yield item.member, None, item.condition
