"""AST back to text: plain `.grace` source (parse → print → parse is the identity on the AST,
spans aside) and an indented dump with spans for `gracec explain --emit ast`. The layout users
see, with comments, alignment and wrapping, is `formatter.py` (`gracec fmt`)."""

from __future__ import annotations

from collections.abc import Callable

from gracelang.lang import ast


def quote(text: str) -> str:
    """A string literal that the parser reads back as `text`."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + escaped.replace("\n", "\\n").replace("\t", "\\t") + '"'


def format_value(value: ast.Value) -> str:
    if isinstance(value, ast.Number):
        return value.text + (f" {value.unit.text}" if value.unit else "")
    if isinstance(value, ast.String):
        return quote(value.value)
    return "true" if value.value else "false"


def format_condition(
    condition: ast.Condition,
    string: Callable[[ast.String], str] = lambda s: quote(s.value),
    inner: bool = False,
) -> str:
    """`task = "a" and (kind = "b" or kind = "c")`: parentheses only where `or` sits inside
    `and`; `string` prints a value (the formatter keeps it as written)."""
    if isinstance(condition, ast.Equals):
        return f"{condition.subject.text} = {string(condition.value)}"
    if isinstance(condition, ast.AllOf):
        return " and ".join(format_condition(t, string, inner=True) for t in condition.terms)
    joined = " or ".join(format_condition(t, string) for t in condition.terms)
    return f"({joined})" if inner else joined


def format_tail(
    threshold: ast.Threshold | None,
    condition: ast.Condition | None,
    string: Callable[[ast.String], str] = lambda s: quote(s.value),
) -> str:
    """` >= 0.9 when task = "x"`: what may follow a criterion's name or declaration."""
    text = f" >= {threshold.value.text}" if threshold is not None else ""
    return text + (f" when {format_condition(condition, string)}" if condition else "")


def format_member(member: ast.Member) -> str:
    return member.name.text + format_tail(member.threshold, None)


def _arguments(arguments: tuple[ast.Argument, ...]) -> str:
    return ", ".join(f"{a.name.text} = {format_value(a.value)}" for a in arguments)


def format_item(item: ast.Item) -> str:
    if isinstance(item, ast.HierarchyDecl):
        return f"hierarchy {item.name.text}"
    if isinstance(item, ast.UseDecl):
        return f"use {quote(item.path.value)}"
    if isinstance(item, ast.CriterionDecl):
        call = f"{item.backend.text}({_arguments(item.arguments)})"
        return f"criterion {item.name.text} = {call}{format_tail(item.threshold, item.condition)}"
    if isinstance(item, ast.PriorityDecl):
        members = " and ".join(format_member(m) for m in item.members)
        return f"priority {item.level}: {members}{format_tail(None, item.condition)}"
    if isinstance(item, ast.RequireDecl):
        return f"require {format_member(item.member)}{format_tail(None, item.condition)}"
    return f"optimize {item.method.text}({_arguments(item.arguments)})"


def format_module(module: ast.Module) -> str:
    return "".join(format_item(item) + "\n" for item in module.items)


def _at(span: ast.Span) -> str:
    return f"@{span.line}:{span.column}-{span.end_line}:{span.end_column}"


def dump_ast(module: ast.Module) -> str:
    lines = [f"Module {module.path}"]
    for item in module.items:
        lines.append(f"  {type(item).__name__} {_at(item.span)}: {format_item(item)}")
        for arg in getattr(item, "arguments", ()):
            unit = getattr(arg.value, "unit", None)
            lines.append(
                f"    Argument {arg.name.text} {_at(arg.span)} = "
                f"{type(arg.value).__name__}({format_value(arg.value)})"
                + (f" unit {unit.text}" if unit else "")
            )
    return "\n".join(lines)
