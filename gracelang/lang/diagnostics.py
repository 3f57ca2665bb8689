"""Diagnostics as data (file, span, severity, message, hint) that also render well.

Rendered form:

    rules/x.grace:5:35: error: unknown parameter 'clearence' for 'collision.boxes'
        5 | criterion clear = collision.boxes(clearence = 2.5 mm)
          |                                   ^^^^^^^^^
          = hint: did you mean 'clearance'? valid parameters: clearance, sharpness

Data form (`Diagnostic.to_dict`, `diagnostics_json`): what `gracec check --format json` prints
and what editors and CI read; the language server converts `Diagnostic` itself.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

from gracelang.lang.ast import Span

JSON_VERSION = 1  # of the `diagnostics_json` document; raised when a field changes meaning


@dataclass(frozen=True)
class Diagnostic:
    path: str
    span: Span
    severity: str  # "error" or "warning"
    code: str  # stable identifier, e.g. "unknown-backend"
    message: str
    hint: str = ""

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON data: the span flattened, 1-based, end exclusive (as `Span`)."""
        return {
            "path": self.path,
            "line": self.span.line,
            "column": self.span.column,
            "end_line": self.span.end_line,
            "end_column": self.span.end_column,
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
            "hint": self.hint,
        }

    @staticmethod
    def from_dict(data: dict[str, Any]) -> Diagnostic:
        """The inverse of `to_dict`."""
        span = Span(data["line"], data["column"], data["end_line"], data["end_column"])
        return Diagnostic(
            data["path"], span, data["severity"], data["code"], data["message"], data["hint"]
        )

    def headline(self) -> str:
        return f"{self.path}:{self.span.line}:{self.span.column}: {self.severity}: {self.message}"

    def render(self, source: str | None) -> str:
        lines = [self.headline()]
        source_line = _line_of(source, self.span.line) if source is not None else None
        if source_line is not None:
            number = str(self.span.line)
            gutter = " " * len(number)
            lines.append(f"    {number} | {source_line}")
            lines.append(f"    {gutter} | {_caret(source_line, self.span)}")
            if self.hint:
                lines.append(f"    {gutter} = hint: {self.hint}")
        elif self.hint:
            lines.append(f"    = hint: {self.hint}")
        return "\n".join(lines)


def _line_of(source: str, line: int) -> str | None:
    """Row `line` as the parser counts rows: only "\n" ends one (not "\u2028", "\x0c", ...)."""
    rows = source.split("\n")
    return rows[line - 1].rstrip("\r") if 1 <= line <= len(rows) else None


def _caret(source_line: str, span: Span) -> str:
    """Spaces up to the span (tabs kept so the caret lines up), then ^ under it."""
    start = max(span.column - 1, 0)
    end = span.end_column - 1 if span.end_line == span.line else len(source_line)
    width = max(end - start, 1)
    prefix = "".join(c if c == "\t" else " " for c in source_line[:start])
    return prefix + "^" * width


def render_all(diagnostics: Iterable[Diagnostic], sources: dict[str, str]) -> str:
    """Every diagnostic, then a count line such as `2 errors, 1 warning`."""
    diagnostics = list(diagnostics)
    blocks = [d.render(sources.get(d.path)) for d in diagnostics]
    errors = sum(d.severity == "error" for d in diagnostics)
    warnings = len(diagnostics) - errors
    counts = [f"{errors} error{'s' * (errors != 1)}"] if errors else []
    if warnings:
        counts.append(f"{warnings} warning{'s' * (warnings != 1)}")
    if counts:
        blocks.append(", ".join(counts))
    return "\n".join(blocks)


def diagnostics_json(files: Iterable[tuple[str, bool, Sequence[Diagnostic]]]) -> dict[str, Any]:
    """The JSON document of a check over (path, ok, diagnostics) per file checked.

    `ok` is the caller's verdict (e.g. `--strict` fails on warnings); a diagnostic's own `path`
    may differ from its file's, when it is in a file reached through `use`.
    """
    files = list(files)
    every = [d for _, _, diagnostics in files for d in diagnostics]
    errors = sum(d.severity == "error" for d in every)
    return {
        "version": JSON_VERSION,
        "files": [
            {"path": path, "ok": ok, "diagnostics": [d.to_dict() for d in diagnostics]}
            for path, ok, diagnostics in files
        ],
        "errors": errors,
        "warnings": len(every) - errors,
    }


@dataclass
class DiagnosticSink:
    """Collects diagnostics for one compilation, in the order they are found."""

    items: list[Diagnostic] = field(default_factory=list)

    def error(self, path: str, span: Span, code: str, message: str, hint: str = "") -> None:
        self.items.append(Diagnostic(path, span, "error", code, message, hint))

    def warning(self, path: str, span: Span, code: str, message: str, hint: str = "") -> None:
        self.items.append(Diagnostic(path, span, "warning", code, message, hint))

    def extend(self, diagnostics: Sequence[Diagnostic]) -> None:
        self.items.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.items)

    def sorted(self) -> list[Diagnostic]:
        """By file (in first-seen order), then by position; stable for equal positions."""
        order = {p: i for i, p in enumerate(dict.fromkeys(d.path for d in self.items))}
        return sorted(self.items, key=lambda d: (order[d.path], d.span.line, d.span.column))
