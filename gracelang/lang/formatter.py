"""The canonical layout of a `.grace` file (`gracec fmt`), with every comment kept.

The layout, in the spirit of gofmt (one answer, few choices):
- one statement a line, in the order the user wrote them (moving statements would move the
  comments about them); single spaces around `=` and after `,` and `:`;
- in a run of consecutive `criterion` lines (no blank line between) the `=` signs line up;
- argument lists fill lines up to 100 columns, continuation lines aligned after the `(`, no
  trailing comma; when a comment sits between two arguments, one argument a line instead;
- numbers, units and strings as written (`2.5 mm`, `1e-3`, `"a\\"b"`);
- blank lines: at most one; those the user wrote between statements are kept, and one is added
  where the kind of statement changes (hierarchy and use, criteria, priorities, optimize); none
  at the start or end, and the text ends with one newline.
Comments stay attached to the statement they precede or follow (see `comments.py`): trailing
comments two spaces after the code, full-line comments on lines of their own.
`format_source(format_source(x)) == format_source(x)`, and the compiled hierarchy is unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import accumulate, pairwise

from gracelang.errors import GraceSyntaxError
from gracelang.lang import ast
from gracelang.lang.comments import Attached, arguments_of, place_comments
from gracelang.lang.parser import parse_with_comments
from gracelang.lang.printer import format_tail, format_value

WIDTH = 100  # columns an argument list may fill; a single argument may run past it
_GROUP = {
    ast.HierarchyDecl: 0,
    ast.UseDecl: 0,
    ast.CriterionDecl: 1,
    ast.PriorityDecl: 2,
    ast.RequireDecl: 2,
    ast.OptimizeDecl: 3,
}


def format_source(text: str, path: str = "<string>") -> str:
    """`text` in the canonical layout; raises `GraceSyntaxError` when it does not parse."""
    module, comments, diagnostics = parse_with_comments(text, path)
    if module is None:
        raise GraceSyntaxError(diagnostics, {path: text})
    source = _Source(text)
    placement = place_comments(module, comments, source.lines)
    statements = [
        _settle(item, a) for item, a in zip(module.items, placement.statements, strict=True)
    ]
    units: list[ast.Comment | _Statement] = []
    for s in statements:
        s.first_unit, s.unit = len(units), len(units) + len(s.before)
        units += [*s.before, s, *s.after]
    units += placement.end
    blank = _blank_lines(units, statements, source)
    _align(statements, blank)
    out: list[str] = []
    for unit, gap in zip(units, blank, strict=True):
        out += [""] * gap
        out += [unit.text] if isinstance(unit, ast.Comment) else unit.render(source)
    return "".join(line + "\n" for line in out)


class _Source:
    """The text, its lines and the blank ones, and slices by span."""

    def __init__(self, text: str):
        self.text = text
        self.lines = text.split("\n")  # as the parser counts lines
        self._offsets = list(accumulate((len(line) + 1 for line in self.lines), initial=0))
        blank = (not line.strip(" \t\r\f") for line in self.lines)
        self._blank_upto = list(accumulate(blank, initial=0))  # [k]: blanks among lines 1..k

    def blank_between(self, after_line: int, before_line: int) -> bool:
        """Whether a blank line lies strictly between the two (1-based) lines."""
        return before_line - after_line > 1 and (
            self._blank_upto[before_line - 1] - self._blank_upto[after_line] > 0
        )

    def raw(self, span: ast.Span) -> str:
        begin = self._offsets[span.line - 1] + span.column - 1
        return self.text[begin : self._offsets[span.end_line - 1] + span.end_column - 1]


@dataclass(eq=False)
class _Statement:
    """A statement with its comments settled for its layout (one trailing comment a line)."""

    item: ast.Item
    exploded: bool  # one argument a line, because comments sit between arguments
    before: list[ast.Comment]
    leading: dict[int, list[ast.Comment]]  # argument index → full-line comments before it
    trailing: dict[int, ast.Comment]  # argument index → comment at the end of its line
    after: list[ast.Comment]
    pad: int = 0  # width of the name column in a run of aligned criteria
    first_unit: int = 0  # index in the unit list of the first of `before`, or of itself
    unit: int = 0  # index in the unit list of the statement itself

    @property
    def lines(self) -> tuple[int, int]:
        return self.item.span.line, self.item.span.end_line

    def render(self, source: _Source) -> list[str]:
        code = _code_lines(self.item, source, self.pad, self.exploded)
        indent = " " * _header_width(self.item, self.pad)
        out: list[str] = []
        for k, line in enumerate(code):
            out += [indent + c.text for c in self.leading.get(k, ())]
            slot = k if self.exploded else max(len(arguments_of(self.item)) - 1, 0)
            end = self.trailing.get(slot) if k == len(code) - 1 or self.exploded else None
            out.append(line + (f"  {end.text}" if end else ""))
        return out


def _settle(item: ast.Item, attached: Attached) -> _Statement:
    """Choose the layout, then move surplus trailing comments onto lines of their own."""
    last = max(len(arguments_of(item)) - 1, 0)
    exploded = bool(attached.leading) or any(k < last for k in attached.trailing)
    before = list(attached.before)
    leading = {k: list(found) for k, found in attached.leading.items()}
    trailing: dict[int, ast.Comment] = {}
    for k, found in attached.trailing.items():
        *surplus, trailing[k] = found
        if exploded and k > 0:
            leading.setdefault(k, []).extend(surplus)
        else:
            before.extend(surplus)
    return _Statement(item, exploded, before, leading, trailing, list(attached.after))


def _unit_lines(unit: ast.Comment | _Statement) -> tuple[int, int]:
    if isinstance(unit, ast.Comment):
        return unit.span.line, unit.span.line
    return unit.lines


def _blank_lines(
    units: list[ast.Comment | _Statement], statements: list[_Statement], source: _Source
) -> list[int]:
    """0 or 1 blank line before each unit: the user's, and one where the group changes."""
    blank = [0] * len(units)
    for i in range(1, len(units)):
        blank[i] = int(source.blank_between(_unit_lines(units[i - 1])[1], _unit_lines(units[i])[0]))
    for prev, s in pairwise(statements):
        gap = range(prev.unit + 1, s.unit + 1)
        if _GROUP[type(prev.item)] != _GROUP[type(s.item)] and not any(blank[i] for i in gap):
            blank[s.first_unit] = 1
    return blank


def _align(statements: list[_Statement], blank: list[int]) -> None:
    """Pad criterion names so that `=` lines up in each run of criteria without blank lines."""
    runs: list[list[_Statement]] = []
    widths: list[int] = []  # the longest name of each run
    for prev, s in zip([None, *statements], statements, strict=False):
        if not isinstance(s.item, ast.CriterionDecl):
            continue
        width = len(s.item.name.text)
        joined = (
            prev is not None
            and isinstance(prev.item, ast.CriterionDecl)
            and not any(blank[prev.unit + 1 : s.unit + 1])
        )
        if joined:
            runs[-1].append(s)
            widths[-1] = max(widths[-1], width)
        else:
            runs.append([s])
            widths.append(width)
    for run, width in zip(runs, widths, strict=True):
        for s in run:
            s.pad = width


def _header(item: ast.CriterionDecl | ast.OptimizeDecl, pad: int) -> str:
    if isinstance(item, ast.CriterionDecl):
        return f"criterion {item.name.text:<{pad}} = {item.backend.text}("
    return f"optimize {item.method.text}("


def _header_width(item: ast.Item, pad: int) -> int:
    return len(_header(item, pad)) if isinstance(item, ast.CriterionDecl | ast.OptimizeDecl) else 0


def _code_lines(item: ast.Item, source: _Source, pad: int, exploded: bool) -> list[str]:
    """The statement's code: one line, or its arguments wrapped after the `(`."""
    if isinstance(item, ast.HierarchyDecl):
        return [f"hierarchy {item.name.text}"]
    if isinstance(item, ast.UseDecl):
        return [f"use {source.raw(item.path.span)}"]
    if isinstance(item, ast.PriorityDecl):
        members = " and ".join(_member(m) for m in item.members)
        return [f"priority {source.raw(item.level_span)}: {members}{_tail(item, source)}"]
    if isinstance(item, ast.RequireDecl):
        return [f"require {_member(item.member)}{_tail(item, source)}"]
    header = _header(item, pad)
    args = [f"{a.name.text} = {_value(a.value, source)}" for a in item.arguments]
    if not args:
        return [header + ")" + _tail(item, source)]
    lines = [header + args[0]]
    for arg in args[1:]:
        if not exploded and len(lines[-1]) + len(", ") + len(arg) + len(")") <= WIDTH:
            lines[-1] += ", " + arg
        else:
            lines[-1] += ","
            lines.append(" " * len(header) + arg)
    lines[-1] += ")" + _tail(item, source)
    return lines


def _member(member: ast.Member) -> str:
    return member.name.text + format_tail(member.threshold, None)


def _tail(item: ast.Item, source: _Source) -> str:
    """A declaration's threshold and a statement's `when`, strings as written."""
    threshold = item.threshold if isinstance(item, ast.CriterionDecl) else None
    condition = getattr(item, "condition", None)
    return format_tail(threshold, condition, lambda s: source.raw(s.span))


def _value(value: ast.Value, source: _Source) -> str:
    return source.raw(value.span) if isinstance(value, ast.String) else format_value(value)
