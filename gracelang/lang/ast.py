"""The AST of a `.grace` file: frozen dataclasses, every node with the span it came from."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Span:
    """1-based line and column of the first character, and of the one after the last."""

    line: int
    column: int
    end_line: int
    end_column: int

    @staticmethod
    def point(line: int = 1, column: int = 1) -> Span:
        return Span(line, column, line, column + 1)


@dataclass(frozen=True)
class Name:
    text: str
    span: Span


@dataclass(frozen=True)
class Number:
    value: float
    text: str  # as written, e.g. "2.5" or "50"
    unit: Name | None
    span: Span

    @property
    def is_integer(self) -> bool:
        return all(c.isdigit() or c in "+-" for c in self.text)


@dataclass(frozen=True)
class String:
    value: str
    span: Span


@dataclass(frozen=True)
class Boolean:
    value: bool
    span: Span


Value = Number | String | Boolean


@dataclass(frozen=True)
class Argument:
    name: Name
    value: Value
    span: Span


@dataclass(frozen=True)
class HierarchyDecl:
    name: Name
    span: Span


@dataclass(frozen=True)
class UseDecl:
    path: String
    span: Span


@dataclass(frozen=True)
class CriterionDecl:
    name: Name
    backend: Name  # dotted, e.g. "collision.boxes"
    arguments: tuple[Argument, ...]
    span: Span


@dataclass(frozen=True)
class PriorityDecl:
    level: int
    level_span: Span
    names: tuple[Name, ...]
    span: Span


@dataclass(frozen=True)
class OptimizeDecl:
    method: Name
    arguments: tuple[Argument, ...]
    span: Span


@dataclass(frozen=True)
class Comment:
    """A `#` comment as written (trailing ASCII whitespace removed); not in `Module.items`."""

    text: str
    span: Span


Item = HierarchyDecl | UseDecl | CriterionDecl | PriorityDecl | OptimizeDecl


@dataclass(frozen=True)
class Module:
    """One parsed file. `path` is what diagnostics print (may be `<string>`)."""

    path: str
    items: tuple[Item, ...]

    def of_type(self, kind: type) -> list:
        return [item for item in self.items if isinstance(item, kind)]
