"""Go to definition: a criterion name (in a priority) to its declaration, in this file or in the
file a `use` brought it from; a `use` path to that file."""

from __future__ import annotations

from lsprotocol import types

from gracelang.lsp.documents import Documents, path_to_uri, uri_to_path
from gracelang.lsp.nodes import declaration_of, target_under_cursor
from gracelang.lsp.positions import LineIndex


def definition(documents: Documents, uri: str, position: types.Position) -> types.Location | None:
    found = target_under_cursor(documents, uri, position)
    if found is None:
        return None
    snapshot, target = found.snapshot, found.target
    if target.kind == "use":
        file = uri_to_path(uri)[1] / target.name.text
        if not file.is_file():
            return None
        start = types.Position(0, 0)
        return types.Location(path_to_uri(str(file)), types.Range(start, start))
    if target.kind not in ("reference", "criterion") or snapshot.program is None:
        return None
    declared = declaration_of(snapshot.program, target.name.text)
    if declared is None:
        return None
    if declared.path == snapshot.path:  # in this document: as of the version that parsed
        return types.Location(uri, snapshot.index.range(declared.decl.name.span))
    source = snapshot.program.sources.get(declared.path, "")
    index = LineIndex(source, documents.encoding)
    return types.Location(path_to_uri(declared.path), index.range(declared.decl.name.span))
