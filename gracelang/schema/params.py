"""Parameter schemas: what a backend (or optimizer method) accepts, as plain data.

The language checks `.grace` files against these schemas without importing any backend code;
the criteria, the optimizer methods and the checks all declare themselves in this vocabulary.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

KINDS = ("length", "angle", "number", "integer", "string", "boolean")

ParamValue = float | int | str | bool  # a parameter's value, in SI


@dataclass(frozen=True)
class Param:
    """One parameter: `default` and the range are in SI; a `None` default means required,
    unless `unset` says what leaving it out means (the criterion then gets None and decides,
    e.g. from the context's robot)."""

    name: str
    kind: str
    default: float | int | str | bool | None
    doc: str
    low: float | None = None
    high: float | None = None
    choices: tuple[str, ...] = ()
    low_open: bool = False  # True: value must be > low rather than >= low
    unset: str = ""  # with a None default: what leaving it out means ("the gripper's ...")

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"parameter {self.name!r}: kind {self.kind!r} not in {KINDS}")

    @property
    def dimension(self) -> str | None:
        return self.kind if self.kind in ("length", "angle") else None

    @property
    def required(self) -> bool:
        return self.default is None and not self.unset

    def accepts(self, si: float) -> bool:
        """Whether the SI value `si` lies in the declared range."""
        if self.low is not None and (si < self.low or (self.low_open and si == self.low)):
            return False
        return self.high is None or si <= self.high

    def describe_range(self) -> str:
        """A human range such as `> 0`, `0 .. 1`, or one of the choices."""
        if self.choices:
            return "one of " + ", ".join(f'"{c}"' for c in self.choices)
        if self.low is not None and self.high is not None:
            return f"{self.low:g} .. {self.high:g}"
        if self.low is not None:
            return f"{'>' if self.low_open else '>='} {self.low:g}"
        if self.high is not None:
            return f"<= {self.high:g}"
        return "any"


@dataclass(frozen=True)
class BackendSchema:
    """What a registered name accepts and a one-line description of it."""

    name: str
    params: tuple[Param, ...]
    doc: str = ""
    extras: dict[str, str] = field(default_factory=dict)

    def param(self, name: str) -> Param | None:
        return next((p for p in self.params if p.name == name), None)

    @property
    def param_names(self) -> list[str]:
        return [p.name for p in self.params]


class SchemaLookup(Protocol):
    """Where the checker finds schemas: the criteria registry, or a test's fake."""

    def schema(self, name: str) -> BackendSchema | None: ...

    def names(self) -> Sequence[str]: ...

    def unavailable_reason(self, name: str) -> str | None: ...
