"""The checks of thresholds, context conditions and requirements (one concern each).

They run in `checks.CHECKS` between the others: `check_thresholds` and `check_conditions` first
(what is written is valid), then the ones that reason about where priorities and criteria apply
(`gracelang.lang.conditions`), on conditions free of errors only.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

from gracelang.lang import ast
from gracelang.lang.check_state import CheckState, Use
from gracelang.lang.conditions import (
    MAX_TESTS,
    SUBJECTS,
    Situation,
    conjoin,
    holds,
)
from gracelang.lang.values import suggest

_PLURAL = {"task": "tasks", "kind": "kinds", "part": "parts"}


def _declared_thresholds(state: CheckState) -> Iterator[tuple[ast.Threshold, str]]:
    for declared in state.criteria.values():
        if declared.decl.threshold is not None:
            yield declared.decl.threshold, declared.path
    for member, _, _ in state.uses():
        if member.threshold is not None:
            yield member.threshold, state.path


def check_thresholds(state: CheckState) -> None:
    """A threshold is a probability strictly between 0 and 1."""
    for threshold, path in _declared_thresholds(state):
        value = threshold.value.value
        if math.isfinite(value) and 0.0 < value < 1.0:
            continue
        state.sink.error(
            path,
            threshold.value.span,
            "threshold-range",
            f"a threshold must lie strictly between 0 and 1, not {threshold.value.text}",
            "it is the probability above which the criterion counts as met, e.g. clear >= 0.9",
        )


def _written_conditions(state: CheckState) -> Iterator[tuple[ast.Condition, str]]:
    """Every condition in the file, and in the criteria its `use` statements bring in."""
    for declared in state.criteria.values():
        if declared.decl.condition is not None:
            yield declared.decl.condition, declared.path
    for item in state.program.main.items:
        condition = getattr(item, "condition", None)
        if condition is not None and not isinstance(item, ast.CriterionDecl):
            yield condition, state.path


def _equals(condition: ast.Condition) -> Iterator[ast.Equals]:
    if isinstance(condition, ast.Equals):
        yield condition
    else:
        for term in condition.terms:
            yield from _equals(term)


def check_conditions(state: CheckState) -> None:
    """Conditions test task, kind or part, against values the task table knows, and not too
    many of them."""
    for condition, path in _written_conditions(state):
        state.conditions.append(condition)
        tests = list(_equals(condition))
        values = {(t.subject.text, t.value.value) for t in tests}
        if len(values) > MAX_TESTS:
            state.invalid.add(id(condition))
            state.sink.error(
                path,
                condition.span,
                "condition-too-large",
                f"a condition may test at most {MAX_TESTS} values; this one tests {len(values)}",
                "split the priority, or state what the situations share",
            )
            continue
        for test in tests:
            if test.subject.text not in SUBJECTS:
                _unknown_subject(state, test, path)
                state.invalid.add(id(condition))
            elif not _check_value(state, test, path):
                state.invalid.add(id(condition))  # not reasoned about: its value is unknown


def _unknown_subject(state: CheckState, test: ast.Equals, path: str) -> None:
    guess = suggest(test.subject.text, list(SUBJECTS))
    lead = f"did you mean '{guess}'? " if guess else ""
    state.sink.error(
        path,
        test.subject.span,
        "unknown-context",
        f"a condition cannot test '{test.subject.text}'",
        lead + 'a condition tests the task, the object\'s kind or a part: task = "handover", '
        'kind = "knife", part = "handle"',
    )


def _check_value(state: CheckState, test: ast.Equals, path: str) -> bool:
    """Whether the value is known (or there is no list to know it by); reports it if not."""
    subject, value = test.subject.text, test.value.value
    known = state.vocabulary.of(subject)
    if not known or value in known:
        return True
    guess = suggest(value, list(known))
    lead = f'did you mean "{guess}"? ' if guess else ""
    listing = f"{_PLURAL[subject]}: {', '.join(known)}"
    if subject == "task":
        state.sink.error(
            path,
            test.value.span,
            "unknown-task",
            f'unknown task "{value}"',
            lead + f"the task table defines {listing.removeprefix('tasks: ')}",
        )
        return False
    where = "object kind" if subject == "kind" else "part name"
    state.sink.warning(
        path,
        test.value.span,
        f"unknown-{subject}",
        f'"{value}" is not a known {where}',
        lead + f"known {listing}; an object of your own may name others",
    )
    return False


def check_conditions_can_hold(state: CheckState) -> None:
    """Every condition can hold in some situation."""
    for condition, path in _written_conditions(state):
        if state.analysable(condition) and not state.mask(condition):
            state.sink.error(
                path,
                condition.span,
                "never-holds",
                "this condition can never hold",
                'a situation has one task and one kind: \'task = "a" and task = "b"\' is '
                "never true; join alternatives with 'or'",
            )


def check_uses_can_apply(state: CheckState) -> None:
    """A criterion named under a condition can apply there: its declaration's condition and
    the statement's can hold together."""
    for member, level, written in state.uses():
        own = state.declaration_condition(member.name.text)
        if written is None or own is None or not state.analysable(written, own):
            continue
        if not state.mask(written) or not state.mask(own):
            continue  # reported by check_conditions_can_hold
        if not state.mask(written) & state.mask(own):
            declaration = state.plain(own)
            place = "this requirement" if level is None else f"priority {level}"
            state.sink.error(
                state.path,
                member.name.span,
                "never-holds",
                f"criterion '{member.name.text}' never applies in {place}",
                f"its declaration applies only when {declaration.text()}",  # type: ignore[union-attr]
            )


def check_priority_numbers(state: CheckState) -> None:
    """Priorities are numbered 1..N, no gaps; a number stands on two lines only when their
    conditions can never hold together. Lines whose conditions are not reasoned about (an
    error, an unknown value) are not compared: pairwise disjoint lines of known values are few
    (one task and one kind each at most), so the comparisons stay few."""
    compared: dict[int, list[tuple[ast.PriorityDecl, int]]] = {}  # number -> (line, mask)
    for decl in state.items(ast.PriorityDecl):
        if decl.level < 1:
            state.sink.error(
                state.path,
                decl.level_span,
                "priority-number",
                "priorities start at 1",
                "1 is the most important",
            )
            continue
        others = compared.setdefault(decl.level, [])
        mask = state.mask(decl.condition) if state.analysable(decl.condition) else 0
        clash = next((o for o, m in others if m & mask), None)
        if clash is not None:
            _duplicate_priority(state, clash, decl)
            continue
        state.levels.setdefault(decl.level, []).append(decl)
        if mask:
            others.append((decl, mask))
    present = sorted(state.levels)
    for expected, decl_level in enumerate(present, start=1):
        if decl_level != expected:
            decl = state.levels[decl_level][0]
            state.sink.error(
                state.path,
                decl.level_span,
                "priority-gap",
                f"priority {decl_level} has no priority {expected} before it",
                f"priorities run 1..N without gaps; renumber it as {expected}",
            )
            break


def _duplicate_priority(state: CheckState, first: ast.PriorityDecl, decl: ast.PriorityDecl) -> None:
    if first.condition is None and decl.condition is None:
        message = f"priority {decl.level} is declared twice"
        hint = f"first at line {first.span.line}; join all its criteria with 'and' on one line"
    else:
        message = f"priority {decl.level} is declared twice for situations that overlap"
        hint = (
            f"first at line {first.span.line}; one number may stand on two lines only when "
            'their conditions never hold together, e.g. when task = "handover" / when task '
            '= "use"'
        )
    state.sink.error(state.path, decl.level_span, "duplicate-priority", message, hint)


def _applying(state: CheckState) -> Iterator[Use]:
    for member, level, written in state.uses():
        if member.name.text not in state.criteria:
            continue
        own = state.declaration_condition(member.name.text)
        if not state.analysable(written, own):
            continue
        where = conjoin(state.plain(written), state.plain(own))
        yield Use(member.name, level, where, state.mask(written) & state.mask(own))


def check_criteria_used_once(state: CheckState) -> None:
    """In any situation a criterion stands in at most one priority or requirement, once."""
    seen: dict[str, list[Use]] = {}
    for use in _applying(state):
        earlier = seen.setdefault(use.name.text, [])
        first = next((e for e in earlier if e.cells & use.cells), None)
        if first is None:
            earlier.append(use)
            continue
        same = first.level == use.level and use.level is not None
        place = "this priority" if same else first.place
        verb = "required" if first.level is None else f"used in {place}"
        message = f"criterion '{use.name.text}' is already {verb}"
        hint = f"first used at line {first.name.span.line}; a criterion belongs to one priority"
        if first.condition is not None or use.condition is not None:
            hint += " (or requirement) in any situation"
        state.sink.error(state.path, use.name.span, "criterion-reused", message, hint)


def check_requirements_declared(state: CheckState) -> None:
    """Every `require` names a declared criterion."""
    declared = list(state.criteria)
    for decl in state.items(ast.RequireDecl):
        name = decl.member.name
        if name.text in state.criteria:
            continue
        guess = suggest(name.text, declared)
        hint = (
            f"did you mean '{guess}'?"
            if guess
            else f"declare it first: criterion {name.text} = BACKEND(...)"
        )
        state.sink.error(
            state.path,
            name.span,
            "undeclared-criterion",
            f"criterion '{name.text}' is not declared",
            hint,
        )


def check_some_level_applies(state: CheckState) -> None:
    """Warn when, in a situation none of the conditions names, no priority is left."""
    decls = state.items(ast.PriorityDecl)
    if not decls or not all(state.analysable(d.condition) for d in decls):
        return
    nowhere = Situation()
    for decl in decls:
        if holds(state.plain(decl.condition), nowhere) and any(
            holds(state.plain(state.declaration_condition(n.text)), nowhere) for n in decl.names
        ):
            return
    state.sink.warning(
        state.path,
        decls[0].span,
        "may-be-empty",
        "no priority applies when none of these conditions holds (e.g. with no task given)",
        "add a priority without 'when', e.g. priority 1: stable",
    )
