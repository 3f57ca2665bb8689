"""Names for sets of scenes in a sweep: `builtin` and seed ranges of the generated families.

    builtin              every scene shipped with gracelang (`gracec scene --list`)
    gen-shelf:100-113    gen-shelf:100, gen-shelf:101, ..., gen-shelf:113 (both ends included)

Any other name passes through unchanged (a built-in scene, `gen-box:3`, a .toml path) and is
checked when it is loaded. Duplicates are dropped, the first occurrence keeps its place.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from gracelang.errors import ParameterError

BUILTIN = "builtin"
_RANGE = re.compile(r"(?P<family>[^:/]+):(?P<first>[^-]*)-(?P<last>.*)")


def expand_scenes(names: Iterable[str]) -> list[str]:
    """`names` with `builtin` and every `FAMILY:FIRST-LAST` range written out."""
    out: list[str] = []
    for name in names:
        out += _expand(name)
    return list(dict.fromkeys(out))


def _expand(name: str) -> list[str]:
    if name == BUILTIN:
        from gracelang.scenes import builtin_scenes

        return list(builtin_scenes())
    match = _RANGE.fullmatch(name)
    if match is None:
        return [name]
    from gracelang.scenes.generate import family_names

    family, first, last = match["family"], match["first"], match["last"]
    if family not in family_names():
        raise _bad(name, f"its family '{family}' is not one of {', '.join(family_names())}")
    if not (first.isdigit() and last.isdigit()):
        raise _bad(name, "FIRST and LAST must be seeds (whole numbers >= 0)")
    if int(first) > int(last):
        raise _bad(name, f"FIRST ({first}) is after LAST ({last})")
    return [f"{family}:{seed}" for seed in range(int(first), int(last) + 1)]


def _bad(name: str, why: str) -> ParameterError:
    return ParameterError(
        "scenes",
        "gracec bench",
        f"the scene range '{name}' is not valid: {why}",
        "write FAMILY:FIRST-LAST, e.g. gen-shelf:0-9 (both ends included)",
    )
