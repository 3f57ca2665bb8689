"""The FILE argument of `check` and `explain`: a path, or the name of a shipped rules file.

A missing file stays what `check` reports for it, the `missing-file` diagnostic (exit 1), with
the shipped names added to its hint so that a user outside the checkout sees what there is.
"""

from __future__ import annotations

from dataclasses import replace

from gracelang import shipped_rules
from gracelang.compiler.frontend import Analysis, analyze_file


def analyze_rules(argument: str) -> tuple[str, Analysis]:
    """The file `argument` stands for, as diagnostics name it, and its analysis."""
    found = shipped_rules.find(argument)
    if found is not None:
        return str(found), analyze_file(found)
    analysis = analyze_file(argument)
    more = shipped_rules.suggestion(argument)
    diagnostics = tuple(
        replace(d, hint=f"{d.hint}; {more}" if d.hint else more)
        if d.code == "missing-file" and d.path == argument
        else d
        for d in analysis.diagnostics
    )
    return argument, replace(analysis, diagnostics=diagnostics)
