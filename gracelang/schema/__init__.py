"""schema: the parameter vocabulary (kinds, units, ranges) of criteria, methods and checks.

Pure data and small pure functions; it imports nothing of gracelang's but `errors`, so that
every stage may declare itself in it (docs/architecture.md, The stages).
"""

from gracelang.schema.check import check_value, check_values
from gracelang.schema.methods import DEFAULT_METHOD, METHOD_LOOKUP, METHODS
from gracelang.schema.params import KINDS, BackendSchema, Param, ParamValue, SchemaLookup
from gracelang.schema.units import SI_SYMBOL, UNITS, Unit, format_si, units_of

__all__ = [
    "DEFAULT_METHOD",
    "KINDS",
    "METHODS",
    "METHOD_LOOKUP",
    "SI_SYMBOL",
    "UNITS",
    "BackendSchema",
    "Param",
    "ParamValue",
    "SchemaLookup",
    "Unit",
    "check_value",
    "check_values",
    "format_si",
    "units_of",
]
