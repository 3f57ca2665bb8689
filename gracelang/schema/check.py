"""One check for a parameter value that does not come from `.grace` source.

Command-line flags, `gracelang.optimize(**overrides)` and service requests pass Python values;
they go through the same schema (kind, range, choices) as an `optimize` block and get the same
messages as the language's diagnostics (`gracelang.lang.values`), raised as `ParameterError`.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

from gracelang.errors import ParameterError
from gracelang.schema.params import BackendSchema, Param, ParamValue
from gracelang.schema.units import SI_SYMBOL, format_si


def where(param: Param, owner: str) -> str:
    """How a message names the parameter: `parameter 'samples' of method 'grace'`."""
    return f"parameter '{param.name}' of {owner}"


def range_message(si: float, param: Param, owner: str) -> str:
    return f"{where(param, owner)} is {format_si(si, param.dimension)}, outside its range"


def range_text_si(param: Param) -> str:
    """The range with SI units, e.g. `>= 0 m` or `0 .. 1`."""
    symbol = f" {SI_SYMBOL[param.dimension]}" if param.dimension else ""
    return param.describe_range().replace(" .. ", f"{symbol} .. ") + symbol


def check_value(param: Param, value: Any, owner: str) -> ParamValue:
    """`value` (already in SI) if it fits `param`, else `ParameterError` saying what fits."""
    if param.kind == "boolean":
        if isinstance(value, bool):
            return value
        raise ParameterError(param.name, owner, f"{where(param, owner)} takes true or false")
    if param.kind == "string":
        return _string(param, value, owner)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        kind = "a whole number" if param.kind == "integer" else "a number"
        raise ParameterError(param.name, owner, f"{where(param, owner)} takes {kind}")
    if not math.isfinite(value):
        raise ParameterError(param.name, owner, f"{where(param, owner)} must be finite")
    if param.kind == "integer" and not float(value).is_integer():
        raise ParameterError(param.name, owner, f"{where(param, owner)} takes a whole number")
    number: ParamValue = int(float(value)) if param.kind == "integer" else float(value)
    if not param.accepts(float(number)):
        hint = f"{param.name} must be {range_text_si(param)}"
        raise ParameterError(param.name, owner, range_message(float(number), param, owner), hint)
    return number


def _string(param: Param, value: Any, owner: str) -> str:
    if not isinstance(value, str):
        raise ParameterError(param.name, owner, f"{where(param, owner)} takes a string")
    if param.choices and value not in param.choices:
        message = f'{where(param, owner)} cannot be "{value}"'
        raise ParameterError(param.name, owner, message, param.describe_range())
    return value


def check_values(schema: BackendSchema, values: Mapping[str, Any], owner: str) -> dict[str, Any]:
    """Every value of `values` checked against `schema`; unknown names are an error too."""
    checked: dict[str, Any] = {}
    for name, value in values.items():
        param = schema.param(name)
        if param is None:
            valid = ", ".join(schema.param_names)
            raise ParameterError(
                name, owner, f"unknown parameter '{name}' for {owner}", f"valid: {valid}"
            )
        checked[name] = check_value(param, value, owner)
    return checked
