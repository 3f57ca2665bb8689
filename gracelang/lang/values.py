"""Checking argument lists against a parameter schema and converting values to SI."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

from gracelang.lang import ast
from gracelang.lang.diagnostics import DiagnosticSink
from gracelang.schema.check import range_message, range_text_si
from gracelang.schema.check import where as param_where
from gracelang.schema.params import BackendSchema, Param, ParamValue
from gracelang.schema.units import SI_SYMBOL, UNITS, units_of


@dataclass(frozen=True)
class ResolvedArguments:
    """Every parameter of the schema with its SI value; `explicit` are those written in source."""

    values: dict[str, ParamValue]
    explicit: frozenset[str]


def suggest(name: str, candidates: list[str]) -> str | None:
    found = difflib.get_close_matches(name, candidates, n=1, cutoff=0.6)
    return found[0] if found else None


def resolve_arguments(
    arguments: tuple[ast.Argument, ...],
    schema: BackendSchema,
    path: str,
    sink: DiagnosticSink,
    owner: str,
    at: ast.Span | None = None,
) -> ResolvedArguments:
    """Check each argument; report problems to `sink`; fill defaults for the rest.

    A missing required parameter is reported at `at`, the owner's name in the source.
    """
    values: dict[str, ParamValue] = {}
    seen: dict[str, ast.Argument] = {}
    for arg in arguments:
        name = arg.name.text
        param = schema.param(name)
        if param is None:
            _unknown_parameter(arg, schema, path, sink, owner)
            continue
        if name in seen:
            sink.error(
                path,
                arg.name.span,
                "duplicate-argument",
                f"parameter '{name}' of {owner} is given twice",
                f"first given at line {seen[name].span.line}",
            )
            continue
        seen[name] = arg
        value = convert_value(arg.value, param, path, sink, owner)
        if value is not None:
            values[name] = value
    for param in schema.params:
        if param.name in values or param.name in seen:
            continue
        if param.required:
            sink.error(
                path,
                at or ast.Span.point(),
                "missing-argument",
                f"{owner} needs parameter '{param.name}'",
                f"{param.name}: {param.doc}",
            )
        elif param.default is not None:  # an `unset` one stays out
            values[param.name] = param.default
    return ResolvedArguments(values, frozenset(seen))


def _unknown_parameter(
    arg: ast.Argument, schema: BackendSchema, path: str, sink: DiagnosticSink, owner: str
) -> None:
    valid = schema.param_names
    guess = suggest(arg.name.text, valid)
    lead = f"did you mean '{guess}'? " if guess else ""
    listing = f"valid parameters: {', '.join(valid)}" if valid else f"{owner} takes no parameters"
    sink.error(
        path,
        arg.name.span,
        "unknown-parameter",
        f"unknown parameter '{arg.name.text}' for {owner}",
        lead + listing,
    )


def convert_value(
    value: ast.Value, param: Param, path: str, sink: DiagnosticSink, owner: str
) -> ParamValue | None:
    """The SI value of `value` for `param`, or None after reporting why it does not fit."""
    where = param_where(param, owner)
    if param.kind == "string":
        return _string(value, param, path, sink, where)
    if param.kind == "boolean":
        if isinstance(value, ast.Boolean):
            return value.value
        sink.error(
            path,
            value.span,
            "wrong-type",
            f"{where} takes true or false",
            f"{param.name}: {param.doc}",
        )
        return None
    if not isinstance(value, ast.Number):
        sink.error(path, value.span, "wrong-type", f"{where} takes a number", _number_hint(param))
        return None
    return _number(value, param, path, sink, where, owner)


def _string(
    value: ast.Value, param: Param, path: str, sink: DiagnosticSink, where: str
) -> str | None:
    if not isinstance(value, ast.String):
        sink.error(
            path,
            value.span,
            "wrong-type",
            f"{where} takes a string in double quotes",
            param.describe_range() if param.choices else f"{param.name}: {param.doc}",
        )
        return None
    if param.choices and value.value not in param.choices:
        guess = suggest(value.value, list(param.choices))
        lead = f'did you mean "{guess}"? ' if guess else ""
        sink.error(
            path,
            value.span,
            "out-of-range",
            f'{where} cannot be "{value.value}"',
            lead + param.describe_range(),
        )
        return None
    return value.value


def _number(
    value: ast.Number, param: Param, path: str, sink: DiagnosticSink, where: str, owner: str
) -> float | int | None:
    si = _to_si(value, param, path, sink, where)
    if si is None:
        return None
    if not math.isfinite(si):
        sink.error(path, value.span, "out-of-range", f"{where} must be finite")
        return None
    if param.kind == "integer":
        if not value.is_integer:
            sink.error(
                path,
                value.span,
                "wrong-type",
                f"{where} takes a whole number",
                f"write {round(si)} instead of {value.text}",
            )
            return None
        si = int(value.text)
    if not param.accepts(si):
        sink.error(
            path,
            value.span,
            "out-of-range",
            range_message(si, param, owner),
            _range_hint(value, param),
        )
        return None
    if value.unit is None and param.dimension is not None:
        sink.warning(
            path,
            value.span,
            "missing-unit",
            f"{where} has no unit; taken as {value.text} {SI_SYMBOL[param.dimension]}",
            f"write the unit to be explicit: {', '.join(units_of(param.dimension))}",
        )
    return si


def _to_si(
    value: ast.Number, param: Param, path: str, sink: DiagnosticSink, where: str
) -> float | None:
    dimension = param.dimension
    if value.unit is None:  # SI; `_number` warns once the value is known to be in range
        return value.value
    unit = UNITS.get(value.unit.text)
    if unit is None:
        units = units_of(dimension) if dimension else list(UNITS)
        guess = suggest(value.unit.text, units)
        lead = f"did you mean '{guess}'? " if guess else ""
        sink.error(
            path,
            value.unit.span,
            "unknown-unit",
            f"unknown unit '{value.unit.text}'",
            lead + f"units: {', '.join(units)}",
        )
        return None
    if dimension is None:
        sink.error(
            path,
            value.unit.span,
            "wrong-unit",
            f"{where} is a plain {param.kind}; it takes no unit",
            f"remove '{unit.symbol}'",
        )
        return None
    if unit.dimension != dimension:
        sink.error(
            path,
            value.unit.span,
            "wrong-unit",
            f"{where} is {'a' if dimension == 'length' else 'an'} {dimension}, "
            f"not {'a' if unit.dimension == 'length' else 'an'} {unit.dimension}",
            f"use one of: {', '.join(units_of(dimension))}",
        )
        return None
    return value.value * unit.to_si


def _range_hint(value: ast.Number, param: Param) -> str:
    hint = f"{param.name} must be {range_text_si(param)}"
    if param.dimension and value.unit is None:
        hint += f"; did you forget a unit, e.g. {value.text} {units_of(param.dimension)[-1]}?"
    return hint


def _number_hint(param: Param) -> str:
    unit = f" with a unit ({', '.join(units_of(param.dimension))})" if param.dimension else ""
    kind = "a whole number" if param.kind == "integer" else "a number"
    return f"{param.name}: {param.doc}; {kind}{unit}"
