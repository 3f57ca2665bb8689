"""Friendly wording for lark's syntax errors: token names become what a user would call them."""

from __future__ import annotations

from collections.abc import Iterable

from lark import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput
from lark.exceptions import UnexpectedToken

LABELS: dict[str, str] = {
    "NAME": "a name",
    "UNIT": "a unit",
    "INT": "a priority number",
    "NUMBER": "a number",
    "STRING": "a string in double quotes",
    "LPAR": "'('",
    "RPAR": "')'",
    "COMMA": "','",
    "EQUAL": "'='",
    "COLON": "':'",
    "DOT": "'.'",
    "HIERARCHY": "'hierarchy'",
    "USE": "'use'",
    "CRITERION": "'criterion'",
    "PRIORITY": "'priority'",
    "REQUIRE": "'require'",
    "OPTIMIZE": "'optimize'",
    "AND": "'and'",
    "OR": "'or'",
    "WHEN": "'when'",
    "_AT_LEAST": "'>='",
    "TRUE": "'true'",
    "FALSE": "'false'",
    "$END": "end of file",
}
STATEMENTS = {"HIERARCHY", "USE", "CRITERION", "PRIORITY", "REQUIRE", "OPTIMIZE"}


def expected_labels(expected: Iterable[str]) -> str:
    """`'criterion', 'priority' or end of file`; statements folded into `a statement`."""
    names = set(expected)
    labels = []
    if names >= STATEMENTS:
        names -= STATEMENTS
        labels.append("a statement (hierarchy, use, criterion, priority, require, optimize)")
    if {"TRUE", "FALSE", "NUMBER", "STRING"} <= names:
        names -= {"TRUE", "FALSE", "NUMBER", "STRING"}
        labels.append("a value (number, string, true or false)")
    labels += sorted(LABELS.get(n, n) for n in names)
    return labels[0] if len(labels) == 1 else ", ".join(labels[:-1]) + " or " + labels[-1]


def _found(e: UnexpectedToken) -> str:
    token = e.token
    if token.type == "$END":
        return "end of file"
    label = LABELS.get(token.type, "")
    text = str(token)
    if token.type in ("NAME", "UNIT"):
        return f"name '{text}'"
    if token.type in ("INT", "NUMBER"):
        return f"number {text}"
    return f"{label or repr(text)}" if token.type in LABELS else f"'{text}'"


def describe_error(
    e: UnexpectedInput, text: str, statement_follows: bool = False
) -> tuple[str, str]:
    """(message, hint) for a lark error; `statement_follows`: the text ends at a next statement."""
    end = "end of statement" if statement_follows else "end of file"
    if isinstance(e, UnexpectedCharacters):
        pos = e.pos_in_stream or 0
        char = text[pos] if pos < len(text) else ""
        allowed = expected_labels(map(str, e.allowed)) if e.allowed else "a statement"
        hint = _char_hint(char, e.allowed or set())
        return f"unexpected character {char!r}; expected {allowed}", hint
    if isinstance(e, UnexpectedEOF):
        return f"unexpected {end}; expected {expected_labels(e.expected)}", ""
    assert isinstance(e, UnexpectedToken)
    expected = e.expected or set()
    found = end if e.token.type == "$END" else _found(e)
    message = f"unexpected {found}; expected {expected_labels(expected)}"
    return message, _token_hint(e, expected)


def _token_hint(e: UnexpectedToken, expected: set[str]) -> str:
    kind = "NAME" if e.token.type == "UNIT" else e.token.type
    if kind == "NAME" and "STRING" in expected and "NUMBER" in expected:
        return f'strings are written in double quotes: "{e.token}"'
    if kind == "NAME" and expected == {"STRING"}:
        return f'a condition tests a value in double quotes: task = "{e.token}"'
    if kind == "EQUAL" and expected == {"STRING"}:
        return "a condition is written with one '=': task = \"handover\""
    if kind in ("NAME", "INT") and expected == {"NUMBER"}:
        return "a threshold is a probability between 0 and 1: clear >= 0.9"
    if kind == "NAME" and "AND" in expected:
        return "criteria of one priority are joined with 'and': priority 2: a and b"
    if kind == "NAME" and expected >= STATEMENTS:
        return "every statement starts with a keyword, e.g. 'criterion NAME = BACKEND(...)'"
    if kind == "NUMBER" and ("INT" in expected or "COLON" in expected):
        return "priorities are whole numbers 1, 2, 3, ..."
    if kind == "OR" and "WHEN" in expected:
        return (
            "'or' joins conditions after 'when'; the criteria of a priority are joined with 'and'"
        )
    if kind == "$END" and "RPAR" in expected:
        return "an argument list is missing its closing ')'"
    if kind == "EQUAL" and "COLON" in expected:
        return "a priority is written 'priority 1: name'"
    if kind == "RPAR" and "EQUAL" in expected:
        return "arguments are written NAME = VALUE"
    return ""


def _char_hint(char: str, allowed: set[str]) -> str:
    if char == "'":
        return 'strings are written in double quotes: "like this"'
    if char == "&":
        return "join criteria, or conditions, with 'and'"
    if char == "|":
        return "join conditions with 'or'"
    if char == "%":
        return "a threshold is a probability between 0 and 1: write 0.9, not 90%"
    if char in "><!" and "_AT_LEAST" in allowed:
        return "a threshold is written NAME >= 0.9"
    if char == '"' and "STRING" not in allowed:
        return (
            "a string stands after 'use', as a parameter value or in a condition (task = \"use\")"
        )
    if char == "-" and allowed and "INT" in allowed:
        return "priorities are whole numbers 1, 2, 3, ..."
    return ""
