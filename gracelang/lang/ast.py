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
class Threshold:
    """`>= 0.9`: the probability at which a criterion counts as met."""

    value: Number
    span: Span  # from `>=` to the end of the number


@dataclass(frozen=True)
class Member:
    """A criterion named in a priority or a `require`, with its threshold if one is written."""

    name: Name
    threshold: Threshold | None
    span: Span


@dataclass(frozen=True)
class Equals:
    """`task = "handover"`: the subject (task, kind or part) and the value it is tested for."""

    subject: Name
    value: String
    span: Span


@dataclass(frozen=True)
class AllOf:
    """`a and b and ...`: two or more terms, none of them an `AllOf`."""

    terms: tuple[Condition, ...]
    span: Span


@dataclass(frozen=True)
class AnyOf:
    """`a or b or ...`: two or more terms, none of them an `AnyOf`."""

    terms: tuple[Condition, ...]
    span: Span


Condition = Equals | AllOf | AnyOf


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
    threshold: Threshold | None = None
    condition: Condition | None = None  # after `when`


@dataclass(frozen=True)
class PriorityDecl:
    level: int
    level_span: Span
    members: tuple[Member, ...]
    span: Span
    condition: Condition | None = None  # after `when`

    @property
    def names(self) -> tuple[Name, ...]:
        return tuple(m.name for m in self.members)


@dataclass(frozen=True)
class RequireDecl:
    """`require NAME [>= θ] [when ...]`: a criterion every returned grasp must meet."""

    member: Member
    span: Span
    condition: Condition | None = None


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


Item = HierarchyDecl | UseDecl | CriterionDecl | PriorityDecl | RequireDecl | OptimizeDecl


@dataclass(frozen=True)
class Module:
    """One parsed file. `path` is what diagnostics print (may be `<string>`)."""

    path: str
    items: tuple[Item, ...]

    def of_type(self, kind: type) -> list:
        return [item for item in self.items if isinstance(item, kind)]
