"""Units of the language and their conversion to SI.

A parameter has a dimension (`length`, `angle`, or none). A literal may carry a unit; it must
match the parameter's dimension and is converted to SI (m, rad) at check time. A bare number is
taken as already in SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Unit:
    symbol: str
    dimension: str  # "length" or "angle"
    to_si: float  # multiply a value in this unit by this to get SI


UNITS: dict[str, Unit] = {
    u.symbol: u
    for u in (
        Unit("m", "length", 1.0),
        Unit("cm", "length", 0.01),
        Unit("mm", "length", 0.001),
        Unit("rad", "angle", 1.0),
        Unit("deg", "angle", math.pi / 180.0),
    )
}

SI_SYMBOL = {"length": "m", "angle": "rad"}


def units_of(dimension: str) -> list[str]:
    """The unit symbols that measure `dimension`, in the order they are declared."""
    return [u.symbol for u in UNITS.values() if u.dimension == dimension]


def format_si(value: float, dimension: str | None) -> str:
    """`0.0025 m`, `0.5236 rad` or `1000` (no unit for dimensionless)."""
    text = f"{value:g}"
    return f"{text} {SI_SYMBOL[dimension]}" if dimension in SI_SYMBOL else text
