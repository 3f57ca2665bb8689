"""Hover: a backend's or method's doc and parameters, a parameter's kind, unit, default and
range, a criterion's declaration."""

from __future__ import annotations

import os

from lsprotocol import types

from gracelang.lang.loader import Program
from gracelang.lsp.documents import Documents, Snapshot
from gracelang.lsp.nodes import Target, declaration_of, target_under_cursor
from gracelang.lsp.positions import LineIndex
from gracelang.lsp.schemas import owner_title, param_markdown, schema_markdown, schema_of


def hover(documents: Documents, uri: str, position: types.Position) -> types.Hover | None:
    found = target_under_cursor(documents, uri, position)
    if found is None:
        return None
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
