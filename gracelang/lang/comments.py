"""Which statement each comment belongs to, decided from positions alone (for the formatter).

The grammar ignores comments, so the AST has none; the parser collects them with their spans.
A comment is attached without looking at the layout, so that formatting the output again
attaches it to the same place:
- `before` a statement: full-line comments between statements, and those inside a statement
  that come before its first argument (on the header line or on lines of their own);
- `trailing` argument k: a comment after argument k (or after a statement without arguments)
  on a line that has code before it; also a comment after the statement on its last line;
- `leading` argument k > 0: a full-line comment inside the argument list before argument k;
- `after` a statement: full-line comments after its last argument, before its `)`;
- the end of the file: comments after the last statement.
"""

from __future__ import annotations

from bisect import bisect_left
from dataclasses import dataclass, field

from gracelang.lang import ast


@dataclass
class Attached:
    """The comments of one statement; argument indices are 0-based (0 also for no arguments)."""

    before: list[ast.Comment] = field(default_factory=list)
    leading: dict[int, list[ast.Comment]] = field(default_factory=dict)
    trailing: dict[int, list[ast.Comment]] = field(default_factory=dict)
    after: list[ast.Comment] = field(default_factory=list)


@dataclass
class Placement:
    statements: list[Attached]  # one per item of the module, in order
    end: list[ast.Comment]  # after the last statement


def _start(span: ast.Span) -> tuple[int, int]:
    return span.line, span.column


def _end(span: ast.Span) -> tuple[int, int]:
    return span.end_line, span.end_column


def arguments_of(item: ast.Item) -> tuple[ast.Argument, ...]:
    return item.arguments if isinstance(item, ast.CriterionDecl | ast.OptimizeDecl) else ()


def place_comments(
    module: ast.Module, comments: tuple[ast.Comment, ...], lines: list[str]
) -> Placement:
    """Attach every comment; `lines` are the source lines (split on newlines, as the parser)."""
    items = module.items
    placement = Placement([Attached() for _ in items], [])
    starts = [_start(item.span) for item in items]
    for comment in comments:
        at = _start(comment.span)
        full_line = not lines[comment.span.line - 1][: comment.span.column - 1].strip(" \t\r\f")
        i = bisect_left(starts, at) - 1  # the last statement that starts before the comment
        if i < 0:
            target = placement.statements[0].before if items else placement.end
            target.append(comment)
        elif at < _end(items[i].span):
            _inside(items[i], placement.statements[i], comment, full_line)
        elif not full_line:  # after the statement, on its last line
            last = max(len(arguments_of(items[i])) - 1, 0)
            placement.statements[i].trailing.setdefault(last, []).append(comment)
        elif i + 1 < len(items):
            placement.statements[i + 1].before.append(comment)
        else:
            placement.end.append(comment)
    return placement


def _inside(item: ast.Item, attached: Attached, comment: ast.Comment, full_line: bool) -> None:
    at = _start(comment.span)
    arg_starts = [_start(a.span) for a in arguments_of(item)]
    if not full_line:
        k = bisect_left(arg_starts, at) - 1  # the last argument that starts before it
        if k < 0 and arg_starts:  # on the header line: `criterion x = b(  # why`
            attached.before.append(comment)
        else:
            attached.trailing.setdefault(max(k, 0), []).append(comment)
        return
    k = bisect_left(arg_starts, at)  # the first argument that starts after it
    if k == 0:
        attached.before.append(comment)
    elif k < len(arg_starts):
        attached.leading.setdefault(k, []).append(comment)
    else:
        attached.after.append(comment)
