"""Hover: a backend's or method's doc and parameters, a parameter's kind, unit, default and
range, a criterion's declaration, a threshold, a condition's subject and value, and the words
`when`, `require` and `or`."""

from __future__ import annotations

import os
import re

from lsprotocol import types

from gracelang.lang.loader import Program
from gracelang.lsp.context import KEYWORDS, subject_markdown, threshold_markdown, value_markdown
from gracelang.lsp.documents import Documents, Snapshot
from gracelang.lsp.nodes import Target, declaration_of, target_under_cursor
from gracelang.lsp.positions import LineIndex
from gracelang.lsp.schemas import owner_title, param_markdown, schema_markdown, schema_of


def hover(documents: Documents, uri: str, position: types.Position) -> types.Hover | None:
    found = target_under_cursor(documents, uri, position)
    if found is None:
        return _keyword(documents, uri, position)
    text = _markdown(found.snapshot, found.target)
    if text is None:
        return None
    return types.Hover(
        contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
        range=found.range,
    )


def _markdown(snapshot: Snapshot, target: Target) -> str | None:
    if target.kind in ("backend", "method"):
        in_optimize = target.kind == "method"
        schema = schema_of(target.name.text, in_optimize)
        if schema is None:
            return None
        return schema_markdown(schema, owner_title(target.name.text, in_optimize))
    if target.kind == "parameter":
        schema = schema_of(target.owner, target.in_optimize)
        param = schema.param(target.name.text) if schema else None
        if param is None:
            return None
        return param_markdown(param, owner_title(target.owner, target.in_optimize))
    if target.kind in ("reference", "criterion") and snapshot.program is not None:
        return _declaration_markdown(snapshot.program, snapshot.path, target.name.text)
    if target.kind == "threshold":
        return threshold_markdown(target.owner, target.name.text)
    if target.kind == "subject":
        return subject_markdown(target.name.text)
    if target.kind == "value":
        return value_markdown(target.owner, target.name.text)
    return None


_WORD = re.compile(r"\w+")


def _keyword(documents: Documents, uri: str, position: types.Position) -> types.Hover | None:
    """The doc of `when`, `require` or `or` under the cursor, outside strings and comments."""
    current = documents.get(uri)
    if current is None:
        return None
    offset = current.index.offset(position)
    line_start = current.text.rfind("\n", 0, offset) + 1
    line_end = current.text.find("\n", offset)
    line = current.text[line_start : len(current.text) if line_end < 0 else line_end]
    before = line[: offset - line_start]
    if "#" in before or before.count('"') % 2:
        return None
    for word in _WORD.finditer(line):
        if word.start() <= offset - line_start <= word.end() and word.group() in KEYWORDS:
            where = current.index.offset_range(line_start + word.start(), line_start + word.end())
            text = KEYWORDS[word.group()]
            return types.Hover(
                contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=text),
                range=where,
            )
    return None


def _declaration_markdown(program: Program, path: str, name: str) -> str | None:
    found = declaration_of(program, name)
    if found is None:
        return None
    source = program.sources.get(found.path, "")
    begin, end = LineIndex(source).offsets(found.decl.span)
    shown = os.path.relpath(found.path, os.path.dirname(path) or ".")
    where = "this file" if found.path == path else f"`{shown}`"
    return f"```grace\n{source[begin:end]}\n```\ndeclared in {where}, line {found.decl.span.line}"
