"""What the server knows of each open document: its text, the analysis, the last good parse.

Every change is checked by the compiler's own front end (`analyze_source`, the checks of `gracec
check`); the program (the parsed module and the criteria its `use` statements bring in, with the
file each came from) is read by the language's own loader. When a change does not parse, the
last program that did stays known, and the file's `use` lines alone are read, so completion still
offers the criteria of used files.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse

from lsprotocol import types

from gracelang.compiler.frontend import Analysis, analyze_source
from gracelang.lang.diagnostics import DiagnosticSink
from gracelang.lang.loader import ImportedCriterion, Program, load_source
from gracelang.lsp.positions import LineIndex


def uri_to_path(uri: str) -> tuple[str, Path]:
    """The path diagnostics name for `uri` and the folder its `use` paths start from."""
    parsed = urlparse(uri)
    if parsed.scheme == "file":
        path = Path(unquote(parsed.path))
        return str(path), path.parent
    return uri, Path.cwd()


def path_to_uri(path: str) -> str:
    """The `file:` URI of a path the loader reported (absolute when the document's was)."""
    return Path(path).absolute().as_uri()


@dataclass
class Snapshot:
    """One version of one document, checked."""

    uri: str
    version: int | None
    text: str
    path: str
    index: LineIndex
    analysis: Analysis
    program: Program | None  # None when this version does not parse
    imported: list[ImportedCriterion]  # what its `use` lines bring in, even if it does not parse


@dataclass
class Documents:
    """The open documents, by URI, and for each the last version that parsed."""

    encoding: str = types.PositionEncodingKind.Utf16
    open: dict[str, Snapshot] = field(default_factory=dict)
    last_good: dict[str, Snapshot] = field(default_factory=dict)

    def update(self, uri: str, text: str, version: int | None = None) -> Snapshot:
        path, base_dir = uri_to_path(uri)
        analysis = analyze_source(text, path, base_dir)
        parses = not any(d.code == "syntax" and d.path == path for d in analysis.diagnostics)
        program = load_source(text, path, DiagnosticSink(), base_dir) if parses else None
        imported = program.imported if program else _imported_by_uses(text, path, base_dir)
        index = LineIndex(text, self.encoding)
        snapshot = Snapshot(uri, version, text, path, index, analysis, program, imported)
        self.open[uri] = snapshot
        if program is not None:
            self.last_good[uri] = snapshot
        return snapshot

    def close(self, uri: str) -> None:
        self.open.pop(uri, None)
        self.last_good.pop(uri, None)

    def get(self, uri: str) -> Snapshot | None:
        return self.open.get(uri)

    def parsed(self, uri: str) -> Snapshot | None:
        """The current version if it parses, else the last one that did (or None)."""
        current = self.open.get(uri)
        if current is not None and current.program is not None:
            return current
        return self.last_good.get(uri)


_USE_LINE = re.compile(r'^[ \t]*use[ \t]+"(?:[^"\\\n]|\\.)*"', re.M)


def _imported_by_uses(text: str, path: str, base_dir: Path) -> list[ImportedCriterion]:
    """The criteria the `use` lines of a text that does not parse would bring in."""
    uses = "\n".join(m.group() for m in _USE_LINE.finditer(text))
    program = load_source(uses, path, DiagnosticSink(), base_dir) if uses else None
    return program.imported if program else []
