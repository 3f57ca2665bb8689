"""Semantic checks: an ordered tuple of small functions, one concern each.

Each check reads the program, adds diagnostics to the sink and may record what it resolved in the
state for the checks after it. All run, so that every problem in a file is reported at once.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeAlias

from gracelang.lang import ast
from gracelang.lang.check_state import CheckState, Declared
from gracelang.lang.context_checks import (
    check_conditions,
    check_conditions_can_hold,
    check_criteria_used_once,
    check_priority_numbers,
    check_requirements_declared,
    check_some_level_applies,
    check_thresholds,
    check_uses_can_apply,
)
from gracelang.lang.values import resolve_arguments, suggest
from gracelang.schema.methods import method_owner

# The deepest hierarchy whose utility stays rank preserving in float64: the sum of N weights up
# to 2^(N-1) must keep a difference of 1 exact, i.e. N * 2^N * 2^-52 < 1/2.
MAX_LEVELS = 45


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


def check_unused_criteria(state: CheckState) -> None:
    """Warn about criteria declared in this file that no priority or requirement uses."""
    used = {member.name.text for member, _, _ in state.uses()}
    for name, declared in state.criteria.items():
        if name not in used and declared.path == state.path:
            state.sink.warning(
                state.path,
                declared.decl.name.span,
                "unused-criterion",
                f"criterion '{name}' is declared but no priority uses it",
                "add it to a priority or a 'require', or remove it",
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
        decl = state.levels[sorted(state.levels)[MAX_LEVELS]][0]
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
    check_thresholds,
    check_conditions,
    check_conditions_can_hold,
    check_priority_numbers,
    check_priority_names,
    check_requirements_declared,
    check_uses_can_apply,
    check_criteria_used_once,
    check_unused_criteria,
    check_not_empty,
    check_some_level_applies,
    check_depth,
    check_optimize,
)
__all__ = ["CHECKS", "MAX_LEVELS", "Check", "CheckState", "Declared"]
