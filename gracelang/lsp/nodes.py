"""The AST node under the cursor, found by walking the parsed module, and declarations."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from lsprotocol import types

from gracelang.lang import ast
from gracelang.lang.loader import Program
from gracelang.lsp.documents import Documents, Snapshot
from gracelang.lsp.positions import LineIndex


@dataclass(frozen=True)
class Target:
    """What the cursor is on.

    `kind` is `backend` (a criterion's backend name), `method` (the optimizer after `optimize`),
    `parameter` (an argument's name; `owner` is the backend or method, `in_optimize` says
    which), `reference` (a criterion name in a priority or a `require`), `criterion` (a
    declared name), `use` (the path of a `use`), `threshold` (the number after `>=`; `owner`
    is the criterion), `subject` (`task`, `kind` or `part` in a condition) or `value` (the
    string a condition tests; `owner` is its subject).
    """

    kind: str
    name: ast.Name
    owner: str = ""
    in_optimize: bool = False


def target_at(module: ast.Module, index: LineIndex, offset: int) -> Target | None:
    """The named thing of `module` at `offset` (0-based, in `index.text`), if any."""
    for item in module.items:
        if not index.contains(item.span, offset):
            continue
        found = _in_item(item, index, offset)
        if found is not None:
            return found
    return None


def _in_item(item: ast.Item, index: LineIndex, offset: int) -> Target | None:
    def on(name: ast.Name) -> bool:
        return index.contains(name.span, offset)

    if isinstance(item, ast.CriterionDecl):
        if on(item.backend):
            return Target("backend", item.backend)
        if on(item.name):
            return Target("criterion", item.name)
        found = _in_arguments(item.arguments, item.backend.text, False, on)
        found = found or _in_threshold(item.threshold, item.name.text, on)
        return found or _in_condition(item.condition, on)
    if isinstance(item, ast.OptimizeDecl):
        if on(item.method):
            return Target("method", item.method)
        return _in_arguments(item.arguments, item.method.text, True, on)
    if isinstance(item, ast.PriorityDecl | ast.RequireDecl):
        members = item.members if isinstance(item, ast.PriorityDecl) else (item.member,)
        for member in members:
            if on(member.name):
                return Target("reference", member.name)
            if (found := _in_threshold(member.threshold, member.name.text, on)) is not None:
                return found
        return _in_condition(item.condition, on)
    if isinstance(item, ast.UseDecl) and index.contains(item.path.span, offset):
        return Target("use", ast.Name(item.path.value, item.path.span))
    return None


def _in_threshold(
    threshold: ast.Threshold | None, owner: str, on: Callable[[ast.Name], bool]
) -> Target | None:
    if threshold is None:
        return None
    number = ast.Name(threshold.value.text, threshold.value.span)
    return Target("threshold", number, owner) if on(number) else None


def _in_condition(condition: ast.Condition | None, on: Callable[[ast.Name], bool]) -> Target | None:
    if condition is None:
        return None
    if isinstance(condition, ast.Equals):
        if on(condition.subject):
            return Target("subject", condition.subject)
        value = ast.Name(condition.value.value, condition.value.span)
        return Target("value", value, condition.subject.text) if on(value) else None
    return next((t for term in condition.terms if (t := _in_condition(term, on))), None)


def _in_arguments(
    arguments: tuple[ast.Argument, ...],
    owner: str,
    in_optimize: bool,
    on: Callable[[ast.Name], bool],
) -> Target | None:
    for argument in arguments:
        if on(argument.name):
            return Target("parameter", argument.name, owner, in_optimize)
    return None


@dataclass(frozen=True)
class Declaration:
    decl: ast.CriterionDecl
    path: str  # the file it is declared in, as the loader names it


def declaration_of(program: Program, name: str) -> Declaration | None:
    """Where criterion `name` is declared: in the document itself, else in a used file."""
    for decl in program.main.of_type(ast.CriterionDecl):
        if decl.name.text == name:
            return Declaration(decl, program.main.path)
    for imported in program.imported:
        if imported.decl.name.text == name:
            return Declaration(imported.decl, imported.path)
    return None


@dataclass(frozen=True)
class Found:
    snapshot: Snapshot  # the version that parsed (this one, or the last good one)
    target: Target
    range: types.Range  # of the target, in the current version


def target_under_cursor(documents: Documents, uri: str, position: types.Position) -> Found | None:
    """The node under the cursor, from this version's parse or else the last good one, as long
    as the text of that node is unchanged."""
    current, parsed = documents.get(uri), documents.parsed(uri)
    if current is None or parsed is None or parsed.program is None:
        return None
    offset = current.index.offset(position)
    target = target_at(parsed.program.main, parsed.index, offset)
    if target is None:
        return None
    begin, end = parsed.index.offsets(target.name.span)
    if current.text[begin:end] != parsed.text[begin:end]:
        return None
    return Found(parsed, target, current.index.offset_range(begin, end))
