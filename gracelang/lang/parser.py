"""Parsing: text → `Module` AST, with every syntax error in the file reported at once.

Lark's LALR parser stops at the first error. To report the others, a file that fails is cut into
statements (a keyword beginning a line starts one) and each is parsed alone, with the rest
of the text blanked so that lines and columns stay true. The grammar ignores comments; the lexer
hands them to `_collect_comment`, so `parse_with_comments` (for the formatter) gets them from the
same single parse.
"""

from __future__ import annotations

import itertools
import re
from contextvars import ContextVar
from functools import cache
from typing import Any

from lark import Lark, Token, Tree, UnexpectedEOF, UnexpectedInput
from lark.exceptions import UnexpectedToken
from lark.tree import Meta

from gracelang.lang import ast
from gracelang.lang.diagnostics import Diagnostic, DiagnosticSink
from gracelang.lang.grammar import grammar_text
from gracelang.lang.syntax_messages import describe_error

_STATEMENT_START = re.compile(r"^[ \t]*(hierarchy|use|criterion|priority|require|optimize)\b", re.M)
_MAX_SYNTAX_ERRORS = 50
_MAX_LEVEL_DIGITS = 9  # a priority needs at most 2 (there are at most 45); int() fails past 4300
_comments: ContextVar[list[Token] | None] = ContextVar("grace_comments", default=None)


def _collect_comment(token: Token) -> Token:
    """Lexer callback for the ignored COMMENT terminal: kept while `parse_with_comments` runs."""
    collected = _comments.get()
    if collected is not None:
        collected.append(token)
    return token


@cache
def _lark() -> Lark:
    # cache: lark keeps the built LALR tables in the temp folder, keyed by grammar and options
    # (building them costs ~0.1 s at every start of `gracec check` and the language server)
    return Lark(
        grammar_text(),
        parser="lalr",
        propagate_positions=True,
        maybe_placeholders=True,
        lexer_callbacks={"COMMENT": _collect_comment},
        cache=True,
    )


class _LiteralTooLarge(Exception):
    def __init__(self, span: ast.Span, digits: int):
        self.span, self.digits = span, digits


def parse(text: str, path: str = "<string>") -> tuple[ast.Module | None, list[Diagnostic]]:
    """Parse `text`; the module is None when there were syntax errors."""
    try:
        tree = _lark().parse(text)
    except UnexpectedInput as whole_file_error:
        return None, _syntax_errors(text, path, whole_file_error)
    try:
        return _to_module(tree, path), []
    except _LiteralTooLarge as e:
        sink = DiagnosticSink()
        message = f"priority number too large ({e.digits} digits)"
        sink.error(path, e.span, "syntax", message, "priorities are whole numbers 1, 2, 3, ...")
        return None, sink.items


def parse_with_comments(
    text: str, path: str = "<string>"
) -> tuple[ast.Module | None, tuple[ast.Comment, ...], list[Diagnostic]]:
    """`parse`, and the file's comments in source order (none when it does not parse)."""
    collected: list[Token] = []
    reset = _comments.set(collected)
    try:
        module, diagnostics = parse(text, path)
    finally:
        _comments.reset(reset)
    if module is None:
        return None, (), diagnostics
    comments = tuple(ast.Comment(str(t).rstrip(" \t\r\f\v"), _span(t)) for t in collected)
    return module, comments, diagnostics


def _syntax_errors(text: str, path: str, first: UnexpectedInput) -> list[Diagnostic]:
    """Every statement that fails alone, or `first` when each parses alone."""
    sink = DiagnosticSink()
    chunks = _statement_chunks(text)
    for begin, end in chunks[:_MAX_SYNTAX_ERRORS]:
        isolated = _blank_outside(text, begin, end)
        try:
            _lark().parse(isolated)
        except UnexpectedInput as e:
            message, hint = describe_error(e, isolated, statement_follows=end < len(text))
            sink.error(path, _error_span(e, isolated), "syntax", message, hint)
    if not sink.items:  # every statement parses alone, but not together
        sink.error(path, _error_span(first, text), "syntax", *describe_error(first, text))
    return sink.items


def _statement_chunks(text: str) -> list[tuple[int, int]]:
    """(begin, end) offsets of each statement: a keyword at a line start begins one."""
    starts = [m.start(1) for m in _STATEMENT_START.finditer(text)]
    bounds = sorted({0, *starts, len(text)})
    return [(b, e) for b, e in itertools.pairwise(bounds) if text[b:e].strip()]


def _blank_outside(text: str, begin: int, end: int) -> str:
    """`text` with everything outside [begin, end) made spaces; newlines kept for positions."""

    def blank(part: str) -> str:
        return "".join(c if c == "\n" else " " for c in part)

    return blank(text[:begin]) + text[begin:end] + blank(text[end:])


def _error_offset(e: UnexpectedInput, text: str) -> int:
    token = getattr(e, "token", None)
    if isinstance(e, UnexpectedEOF) or getattr(token, "type", "") == "$END":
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
    line, column = _line_column(text, offset)
    width = 1
    if isinstance(e, UnexpectedToken) and isinstance(e.token, Token) and e.token.type != "$END":
        width = max(len(str(e.token).splitlines()[0] if str(e.token) else " "), 1)
    return ast.Span(line, column, line, column + width)


def _line_column(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return line, column


def _span(meta_or_token: Meta | Token) -> ast.Span:
    m = meta_or_token
    # lark types the positions as optional; with propagate_positions every node has them
    return ast.Span(m.line, m.column, m.end_line, m.end_column)  # type: ignore[arg-type]


def _name(token: Token) -> ast.Name:
    return ast.Name(str(token), _span(token))


def _value(tree: Tree) -> ast.Value:
    span = _span(tree.meta)
    kids: list[Any] = tree.children
    if tree.data == "number":
        number, unit = kids
        return ast.Number(float(number), str(number), _name(unit) if unit else None, span)
    if tree.data == "string":
        return ast.String(_unquote(str(kids[0])), span)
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
            name, value = list[Any](arg.children)
            args.append(ast.Argument(_name(name), _value(value), _span(arg.meta)))
    return tuple(args)


def _threshold(tree: Tree | None) -> ast.Threshold | None:
    if tree is None:
        return None
    number: Token = tree.children[0]  # type: ignore[assignment]
    value = ast.Number(float(number), str(number), None, _span(number))
    return ast.Threshold(value, _span(tree.meta))


def _member(tree: Tree) -> ast.Member:
    name, threshold = list[Any](tree.children)
    return ast.Member(_name(name), _threshold(threshold), _span(tree.meta))


def _condition(tree: Tree) -> ast.Condition:
    """An `equals`, `all_of` or `any_of` tree; a group of the same kind inside (`a and (b and
    c)`) joins its parent, so that printing without the parentheses parses back the same."""
    kids = list[Any](tree.children)
    if tree.data == "equals":
        subject, value = kids
        return ast.Equals(
            _name(subject), ast.String(_unquote(str(value)), _span(value)), _span(tree.meta)
        )
    kind = ast.AllOf if tree.data == "all_of" else ast.AnyOf
    terms: list[ast.Condition] = []
    for kid in kids:
        term = _condition(kid)
        terms.extend(term.terms if isinstance(term, kind) else (term,))
    return kind(tuple(terms), _span(tree.meta))


def _when(tree: Tree | None) -> ast.Condition | None:
    return None if tree is None else _condition(tree.children[0])


def _item(tree: Tree) -> ast.Item:
    span, kids = _span(tree.meta), list[Any](tree.children)
    if tree.data == "hierarchy_decl":
        return ast.HierarchyDecl(_name(kids[0]), span)
    if tree.data == "use_decl":
        return ast.UseDecl(ast.String(_unquote(str(kids[0])), _span(kids[0])), span)
    if tree.data == "criterion_decl":
        name, backend, arguments, threshold, when = kids
        parts = backend.children
        backend_span = ast.Span(
            parts[0].line, parts[0].column, parts[-1].end_line, parts[-1].end_column
        )
        dotted = ast.Name(".".join(str(p) for p in parts), backend_span)
        return ast.CriterionDecl(
            _name(name), dotted, _arguments(arguments), span, _threshold(threshold), _when(when)
        )
    if tree.data == "priority_decl":
        level, *members, when = kids
        digits = len(str(level).lstrip("0"))
        if digits > _MAX_LEVEL_DIGITS:
            raise _LiteralTooLarge(_span(level), digits)
        return ast.PriorityDecl(
            int(level), _span(level), tuple(_member(m) for m in members), span, _when(when)
        )
    if tree.data == "require_decl":
        member, when = kids
        return ast.RequireDecl(_member(member), span, _when(when))
    if tree.data == "optimize_decl":
        method, arguments = kids
        return ast.OptimizeDecl(_name(method), _arguments(arguments), span)
    raise AssertionError(f"grammar rule without an AST node: {tree.data}")


def _to_module(tree: Tree, path: str) -> ast.Module:
    return ast.Module(path, tuple(_item(child) for child in tree.children))
