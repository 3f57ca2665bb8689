"""The compiler's diagnostics as LSP diagnostics for one document.

The same diagnostics `gracec check` prints: severity and stable code kept, the hint appended to
the message. A problem inside a used file is shown at the `use` that brought the file in (the
document is all the client asked about), with the problem's own place as related information.
"""

from __future__ import annotations

import os

from lsprotocol import types

from gracelang.lang import ast
from gracelang.lang.diagnostics import Diagnostic
from gracelang.lsp.documents import Snapshot, path_to_uri
from gracelang.lsp.positions import LineIndex

SOURCE = "gracec"
_SEVERITY = {"error": types.DiagnosticSeverity.Error, "warning": types.DiagnosticSeverity.Warning}


def lsp_diagnostics(snapshot: Snapshot) -> list[types.Diagnostic]:
    """Every diagnostic of the snapshot's analysis, placed in the document."""
    found = []
    for d in snapshot.analysis.diagnostics:
        if d.path == snapshot.path:
            found.append(_convert(d, snapshot.index.range(d.span)))
        else:
            found.append(_foreign(d, snapshot))
    return found


def _message(d: Diagnostic) -> str:
    return f"{d.message}\nhint: {d.hint}" if d.hint else d.message


def _convert(
    d: Diagnostic,
    where: types.Range,
    related: list[types.DiagnosticRelatedInformation] | None = None,
) -> types.Diagnostic:
    return types.Diagnostic(
        range=where,
        message=_message(d),
        severity=_SEVERITY.get(d.severity, types.DiagnosticSeverity.Error),
        code=d.code,
        source=SOURCE,
        related_information=related,
    )


def _foreign(d: Diagnostic, snapshot: Snapshot) -> types.Diagnostic:
    """A diagnostic in a used file, shown at the `use` of that file (or the first `use`)."""
    uses = snapshot.program.main.of_type(ast.UseDecl) if snapshot.program else []
    folder = os.path.dirname(snapshot.path)
    use = next(
        (u for u in uses if os.path.normpath(os.path.join(folder, u.path.value)) == d.path),
        uses[0] if uses else None,
    )
    where = snapshot.index.range(use.path.span) if use else snapshot.index.offset_range(0, 0)
    source = snapshot.analysis.sources.get(d.path, "")
    related = types.DiagnosticRelatedInformation(
        location=types.Location(
            path_to_uri(d.path), LineIndex(source, snapshot.index.encoding).range(d.span)
        ),
        message=_message(d),
    )
    foreign = Diagnostic(d.path, d.span, d.severity, d.code, f"in '{d.path}': {d.message}", d.hint)
    return _convert(foreign, where, [related])
