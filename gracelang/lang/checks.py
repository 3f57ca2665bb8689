"""Semantic checks: an ordered tuple of small functions, one concern each.

Each check reads the program, adds diagnostics to the sink and may record what it resolved in the
state for the checks after it. All run, so that every problem in a file is reported at once.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypeAlias

from gracelang.lang import ast
from gracelang.lang.diagnostics import DiagnosticSink
from gracelang.lang.loader import Program
from gracelang.lang.values import ResolvedArguments, resolve_arguments, suggest
from gracelang.schema.methods import method_owner
from gracelang.schema.params import SchemaLookup

# The deepest hierarchy whose utility stays rank preserving in float64: the sum of N weights up
# to 2^(N-1) must keep a difference of 1 exact, i.e. N * 2^N * 2^-52 < 1/2.
MAX_LEVELS = 45


@dataclass(frozen=True)
class Declared:
    decl: ast.CriterionDecl
    path: str


@dataclass
class CheckState:
    program: Program
    backends: SchemaLookup
    optimizers: SchemaLookup
    sink: DiagnosticSink
    criteria: dict[str, Declared] = field(default_factory=dict)
    arguments: dict[str, ResolvedArguments] = field(default_factory=dict)
    levels: dict[int, ast.PriorityDecl] = field(default_factory=dict)
    optimize: tuple[ast.OptimizeDecl, ResolvedArguments] | None = None

    @property
    def path(self) -> str:
        return self.program.main.path

    def items(self, kind: type) -> list:
        return self.program.main.of_type(kind)


Check: TypeAlias = Callable[[CheckState], None]


def check_single_headers(state: CheckState) -> None:
    """At most one `hierarchy` and one `optimize` statement."""
    for kind, word in ((ast.HierarchyDecl, "hierarchy"), (ast.OptimizeDecl, "optimize")):
        decls = state.items(kind)
        for extra in decls[1:]:
            state.sink.error(
                state.path,
                extra.span,
                f"duplicate-{word}",
                f"a file has at most one '{word}' statement",
                f"the first is at line {decls[0].span.line}",
            )


def check_duplicate_criteria(state: CheckState) -> None:
    """Each criterion name is declared once, here or in a used file."""
    local = [Declared(d, state.path) for d in state.items(ast.CriterionDecl)]
    imported = [Declared(i.decl, i.path) for i in state.program.imported]
    for declared in imported + local:
        name = declared.decl.name.text
        first = state.criteria.get(name)
        if first is None:
            state.criteria[name] = declared
            continue
        origin = "" if first.path == declared.path else f" of {first.path}"
        state.sink.error(
            declared.path,
            declared.decl.name.span,
            "duplicate-criterion",
            f"criterion '{name}' is already declared",
            f"first declared at line {first.decl.span.line}{origin}",
        )


def check_backends(state: CheckState) -> None:
    """Every backend is registered and can run here (its libraries are installed), else say
    why or suggest a near name."""
    for declared in state.criteria.values():
        backend = declared.decl.backend
        known = state.backends.schema(backend.text) is not None
        reason = state.backends.unavailable_reason(backend.text)
        if known and not reason:
            continue
        if reason:
            state.sink.error(
                declared.path,
                backend.span,
                "unavailable-backend",
                f"criterion backend '{backend.text}' cannot be loaded here",
                reason,
            )
            continue
        names = list(state.backends.names())
        guess = suggest(backend.text, names)
        hint = (f"did you mean '{guess}'? " if guess else "") + f"available: {', '.join(names)}"
        state.sink.error(
            declared.path,
            backend.span,
            "unknown-backend",
            f"unknown criterion backend '{backend.text}'",
            hint,
        )


def check_arguments(state: CheckState) -> None:
    """Arguments match the backend's schema: names, types, units, ranges; convert to SI."""
    for name, declared in state.criteria.items():
        schema = state.backends.schema(declared.decl.backend.text)
        if schema is not None:
            state.arguments[name] = resolve_arguments(
                declared.decl.arguments,
                schema,
                declared.path,
                state.sink,
                f"'{declared.decl.backend.text}'",
                declared.decl.backend.span,
            )


def check_priority_numbers(state: CheckState) -> None:
    """Priorities are numbered 1..N, each number once, no gaps."""
    for decl in state.items(ast.PriorityDecl):
        first = state.levels.get(decl.level)
        if first is not None:
            state.sink.error(
                state.path,
                decl.level_span,
                "duplicate-priority",
                f"priority {decl.level} is declared twice",
                f"first at line {first.span.line}; join all its criteria with 'and' on one line",
            )
        elif decl.level < 1:
            state.sink.error(
                state.path,
                decl.level_span,
                "priority-number",
                "priorities start at 1",
                "1 is the most important",
            )
        else:
            state.levels[decl.level] = decl
    present = sorted(state.levels)
    for expected, decl_level in enumerate(present, start=1):
        if decl_level != expected:
            decl = state.levels[decl_level]
            state.sink.error(
                state.path,
                decl.level_span,
                "priority-gap",
                f"priority {decl_level} has no priority {expected} before it",
                f"priorities run 1..N without gaps; renumber it as {expected}",
            )
            break


def check_priority_names(state: CheckState) -> None:
    """Every name in a priority is a declared criterion."""
    declared = list(state.criteria)
    for decl in state.items(ast.PriorityDecl):
        for name in decl.names:
            if name.text in state.criteria:
                continue
            guess = suggest(name.text, declared)
            hint = (
                f"did you mean '{guess}'?"
                if guess
                else (
                    f"declared criteria: {', '.join(declared)}"
                    if declared
                    else f"declare it first: criterion {name.text} = BACKEND(...)"
                )
            )
            state.sink.error(
                state.path,
                name.span,
                "undeclared-criterion",
                f"criterion '{name.text}' is not declared",
                hint,
            )


def check_criteria_used_once(state: CheckState) -> None:
    """A criterion stands in at most one priority, once."""
    first_use: dict[str, tuple[int, ast.Name]] = {}
    for decl in state.items(ast.PriorityDecl):
        for name in decl.names:
            if name.text not in state.criteria:
                continue
            if name.text in first_use:
                level, where = first_use[name.text]
                place = "this priority" if level == decl.level else f"priority {level}"
                state.sink.error(
                    state.path,
                    name.span,
                    "criterion-reused",
                    f"criterion '{name.text}' is already used in {place}",
                    f"first used at line {where.span.line}; a criterion belongs to one priority",
                )
            else:
                first_use[name.text] = (decl.level, name)


def check_unused_criteria(state: CheckState) -> None:
    """Warn about criteria declared in this file that no priority uses."""
    used = {n.text for d in state.items(ast.PriorityDecl) for n in d.names}
    for name, declared in state.criteria.items():
        if name not in used and declared.path == state.path:
            state.sink.warning(
                state.path,
                declared.decl.name.span,
                "unused-criterion",
                f"criterion '{name}' is declared but no priority uses it",
                "add it to a priority or remove it",
            )


def check_not_empty(state: CheckState) -> None:
    """A hierarchy has at least one priority."""
    if not state.items(ast.PriorityDecl):
        state.sink.error(
            state.path,
            ast.Span.point(),
            "empty-hierarchy",
            "the hierarchy has no priorities",
            "add at least one line such as 'priority 1: NAME'",
        )


def check_depth(state: CheckState) -> None:
    """No more levels than float64 can rank exactly."""
    if len(state.levels) > MAX_LEVELS:
        decl = state.levels[sorted(state.levels)[MAX_LEVELS]]
        state.sink.error(
            state.path,
            decl.level_span,
            "too-deep",
            f"{len(state.levels)} priorities are too many to stay rank preserving",
            f"at most {MAX_LEVELS} priorities keep U exact in float64; put "
            f"criteria of equal importance in one priority",
        )


def check_optimize(state: CheckState) -> None:
    """The optimizer method exists and its arguments fit its schema."""
    decls = state.items(ast.OptimizeDecl)
    if not decls:
        return
    decl = decls[0]
    schema = state.optimizers.schema(decl.method.text)
    if schema is None:
        names = list(state.optimizers.names())
        guess = suggest(decl.method.text, names)
        hint = (f"did you mean '{guess}'? " if guess else "") + f"methods: {', '.join(names)}"
        state.sink.error(
            state.path,
            decl.method.span,
            "unknown-method",
            f"unknown optimizer '{decl.method.text}'",
            hint,
        )
        return
    resolved = resolve_arguments(
        decl.arguments,
        schema,
        state.path,
        state.sink,
        method_owner(decl.method.text),
        decl.method.span,
    )
    state.optimize = (decl, resolved)


CHECKS: tuple[Check, ...] = (
    check_single_headers,
    check_duplicate_criteria,
    check_backends,
    check_arguments,
    check_priority_numbers,
    check_priority_names,
    check_criteria_used_once,
    check_unused_criteria,
    check_not_empty,
    check_depth,
    check_optimize,
)
