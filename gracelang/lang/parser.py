"""Parsing: text → `Module` AST, with every syntax error in the file reported at once.

Lark's LALR parser stops at the first error. To report the others, the statement that holds the
error is blanked out (newlines kept, so positions stay true) and the text parsed again, until it
parses or nothing is left to blank.
"""

from __future__ import annotations

import re
from functools import cache

from lark import Lark, Token, Tree, UnexpectedEOF, UnexpectedInput
from lark.exceptions import UnexpectedToken

from gracelang.lang import ast
from gracelang.lang.diagnostics import Diagnostic, DiagnosticSink
from gracelang.lang.grammar import grammar_text
from gracelang.lang.syntax_messages import STATEMENTS, describe_error

_STATEMENT_START = re.compile(r"^[ \t]*(hierarchy|use|criterion|priority|optimize)\b", re.M)
_MAX_SYNTAX_ERRORS = 50


@cache
def _lark() -> Lark:
    return Lark(grammar_text(), parser="lalr", propagate_positions=True, maybe_placeholders=True)


def parse(text: str, path: str = "<string>") -> tuple[ast.Module | None, list[Diagnostic]]:
    """Parse `text`; the module is None when there were syntax errors."""
    sink = DiagnosticSink()
    current = text
    for _ in range(_MAX_SYNTAX_ERRORS):
        try:
            tree = _lark().parse(current)
        except UnexpectedInput as e:
            sink.error(path, _error_span(e, current), "syntax", *describe_error(e, current))
            blanked = _blank_statement(current, _error_offset(e, current))
            if blanked == current:
                break
            current = blanked
            continue
        if sink.has_errors:
            break
        return _to_module(tree, path), []
    return None, sink.items


def _error_offset(e: UnexpectedInput, text: str) -> int:
    if isinstance(e, UnexpectedEOF) or (
        getattr(e, "token", None) is not None and (getattr(e.token, "type", "") == "$END")
    ):
        return len(text)
    pos = getattr(e, "pos_in_stream", None)
    return len(text) if pos is None else pos


def _error_span(e: UnexpectedInput, text: str) -> ast.Span:
    offset = _error_offset(e, text)
    if offset >= len(text):  # end of file: point just after the last non-space character
        stripped = text.rstrip()
        offset = max(len(stripped) - 1, 0) if stripped else 0
        line, column = _line_column(text, offset)
        return ast.Span.point(line, column + (1 if stripped else 0))
    if _is_statement_keyword(e):  # point after the unfinished statement, not at the next one
        before = text[:offset].rstrip()
        if before:
            line, column = _line_column(text, len(before) - 1)
            return ast.Span.point(line, column + 1)
    line, column = _line_column(text, offset)
    width = 1
    if isinstance(e, UnexpectedToken) and isinstance(e.token, Token) and e.token.type != "$END":
        width = max(len(str(e.token).splitlines()[0] if str(e.token) else " "), 1)
    return ast.Span(line, column, line, column + width)


def _is_statement_keyword(e: UnexpectedInput) -> bool:
    token = getattr(e, "token", None)
    return isinstance(e, UnexpectedToken) and getattr(token, "type", "") in STATEMENTS


def _line_column(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, column


def _blank_statement(text: str, offset: int) -> str:
    """Replace the statement around `offset` with spaces, keeping newlines."""
    starts = [m.start(1) for m in _STATEMENT_START.finditer(text)]
    if offset in starts:  # the statement before this keyword is the unfinished one
        begin = max((s for s in starts if s < offset), default=0)
    else:
        begin = max((s for s in starts if s <= offset), default=0)
    end = min((s for s in starts if s > begin), default=len(text))
    if end <= begin:
        return text
    blank = "".join(c if c == "\n" else " " for c in text[begin:end])
    return text[:begin] + blank + text[end:]


def _span(meta_or_token: object) -> ast.Span:
    m = meta_or_token
    return ast.Span(m.line, m.column, m.end_line, m.end_column)  # type: ignore[attr-defined]


def _name(token: Token) -> ast.Name:
    return ast.Name(str(token), _span(token))


def _value(tree: Tree) -> ast.Value:
    span = _span(tree.meta)
    if tree.data == "number":
        number, unit = tree.children
        return ast.Number(float(number), str(number), _name(unit) if unit else None, span)
    if tree.data == "string":
        return ast.String(_unquote(str(tree.children[0])), span)
    return ast.Boolean(tree.data == "true", span)


def _unquote(literal: str) -> str:
    body = literal[1:-1]
    return re.sub(r"\\(.)", lambda m: {"n": "\n", "t": "\t"}.get(m.group(1), m.group(1)), body)


def _arguments(tree: Tree | None) -> tuple[ast.Argument, ...]:
    if tree is None:
        return ()
    args = []
    for arg in tree.children:
        if isinstance(arg, Tree):
            name, value = arg.children
            args.append(ast.Argument(_name(name), _value(value), _span(arg.meta)))
    return tuple(args)


def _item(tree: Tree) -> ast.Item:
    span, kids = _span(tree.meta), tree.children
    if tree.data == "hierarchy_decl":
        return ast.HierarchyDecl(_name(kids[0]), span)
    if tree.data == "use_decl":
        return ast.UseDecl(ast.String(_unquote(str(kids[0])), _span(kids[0])), span)
    if tree.data == "criterion_decl":
        name, backend, arguments = kids
        parts = backend.children
        backend_span = ast.Span(
            parts[0].line, parts[0].column, parts[-1].end_line, parts[-1].end_column
        )
        dotted = ast.Name(".".join(str(p) for p in parts), backend_span)
        return ast.CriterionDecl(_name(name), dotted, _arguments(arguments), span)
    if tree.data == "priority_decl":
        level, *names = kids
        return ast.PriorityDecl(int(level), _span(level), tuple(_name(n) for n in names), span)
    if tree.data == "optimize_decl":
        method, arguments = kids
        return ast.OptimizeDecl(_name(method), _arguments(arguments), span)
    raise AssertionError(f"grammar rule without an AST node: {tree.data}")


def _to_module(tree: Tree, path: str) -> ast.Module:
    return ast.Module(path, tuple(_item(child) for child in tree.children))
