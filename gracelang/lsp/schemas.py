"""The schemas the server explains: criterion backends and optimizer methods, as Markdown.

Backends come through the front end's `default_backends()` (the criteria registry, whose built-in
schemas are data, so no backend library is imported); methods from `gracelang.schema.methods`.
"""

from __future__ import annotations

from gracelang.compiler.frontend import default_backends
from gracelang.schema.check import range_text_si
from gracelang.schema.methods import METHOD_LOOKUP, method_owner
from gracelang.schema.params import BackendSchema, Param, SchemaLookup
from gracelang.schema.units import SI_SYMBOL, format_si, units_of


def backends() -> SchemaLookup:
    return default_backends()


def methods() -> SchemaLookup:
    return METHOD_LOOKUP


def schema_of(owner: str, in_optimize: bool) -> BackendSchema | None:
    """The schema of a backend (`collision.boxes`) or, in `optimize`, of a method (`grace`)."""
    return (methods() if in_optimize else backends()).schema(owner)


def kind_text(param: Param) -> str:
    """`length [m]`, `integer`, ..."""
    return f"{param.kind} [{SI_SYMBOL[param.dimension]}]" if param.dimension else param.kind


def default_text(param: Param) -> str:
    if param.required:
        return "required"
    if param.default is None:
        return param.unset
    if isinstance(param.default, bool):
        return "true" if param.default else "false"
    if isinstance(param.default, str):
        return f'"{param.default}"'
    if isinstance(param.default, int | float):
        return format_si(float(param.default), param.dimension)
    return str(param.default)


def param_markdown(param: Param, owner: str) -> str:
    """One parameter: kind, unit, default, range and doc."""
    lines = [
        f"**{param.name}** ({owner}): {param.doc}",
        "",
        f"- kind: {kind_text(param)}",
        f"- default: {default_text(param)}",
        f"- range: {range_text_si(param) if not param.choices else param.describe_range()}",
    ]
    if param.dimension:
        lines.append(f"- units: {', '.join(units_of(param.dimension))} (a bare number is SI)")
    return "\n".join(lines)


def schema_markdown(schema: BackendSchema, title: str) -> str:
    """A backend or method: its doc and a table of its parameters."""
    lines = [f"**{title}**", "", schema.doc, ""]
    if not schema.params:
        return "\n".join([*lines, "no parameters"])
    lines += ["| parameter | kind | default | range | |", "|---|---|---|---|---|"]
    for p in schema.params:
        span = range_text_si(p) if not p.choices else p.describe_range()
        row = (p.name, kind_text(p), default_text(p), span, p.doc)
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |")
    return "\n".join(lines)


def owner_title(owner: str, in_optimize: bool) -> str:
    return method_owner(owner) if in_optimize else f"criterion backend '{owner}'"
