"""Reading `.grace` files and following their `use` statements.

A `use` imports the criterion declarations of another file (its priorities are its own business).
Paths are relative to the file that says `use`; a file reached twice is read once; a cycle is an
error at the `use` that closes it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from gracelang.lang import ast
from gracelang.lang.diagnostics import DiagnosticSink
from gracelang.lang.parser import parse
from gracelang.lang.source_file import Refused, read_bounded


@dataclass(frozen=True)
class ImportedCriterion:
    decl: ast.CriterionDecl
    path: str  # the file it was declared in, as diagnostics print it


@dataclass
class Program:
    """The main module, the criteria its `use` statements bring in, and every source read."""

    main: ast.Module
    imported: list[ImportedCriterion] = field(default_factory=list)
    sources: dict[str, str] = field(default_factory=dict)


def read_text(
    path: Path,
    shown: str,
    sink: DiagnosticSink,
    at: tuple[str, ast.Span] | None,
    sources: dict[str, str],
) -> str | None:
    """The file's text, or None after reporting why it cannot be had (at `at`, or at 1:1).

    A file that is not UTF-8 is still kept in `sources` (bad bytes replaced) for the caret.
    """
    where_path, where_span = at if at else (shown, ast.Span.point())
    try:
        data = read_bounded(path, shown)
    except FileNotFoundError:
        sink.error(
            where_path,
            where_span,
            "missing-file",
            f"cannot find '{shown}'",
            "paths are relative to the file that uses them; looked "
            + (f"next to '{where_path}'" if at else "from the current folder"),
        )
        return None
    except Refused as e:
        sink.error(where_path, where_span, e.code, e.message, e.hint)
        return None
    except (OSError, ValueError) as e:  # ValueError: a path the OS cannot encode
        sink.error(
            where_path,
            where_span,
            "unreadable-file",
            f"cannot read '{shown}': {getattr(e, 'strerror', None) or e}",
        )
        return None
    return _decode(data, shown, sink, sources)


def _decode(data: bytes, shown: str, sink: DiagnosticSink, sources: dict[str, str]) -> str | None:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line_start = data.rfind(b"\n", 0, e.start) + 1
        line = data.count(b"\n", 0, e.start) + 1
        column = len(data[line_start : e.start].decode("utf-8", errors="replace")) + 1
        sources[shown] = data.decode("utf-8", errors="replace")
        sink.error(
            shown,
            ast.Span.point(line, column),
            "not-utf8",
            f"'{shown}' is not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start})",
            "save the file as UTF-8",
        )
        return None


def load_source(text: str, path: str, sink: DiagnosticSink, base_dir: Path) -> Program | None:
    """Parse `text` (shown as `path`) and resolve its `use` statements from `base_dir`."""
    module, errors = parse(text, path)
    sink.extend(errors)
    if module is None:
        return None
    program = Program(module, sources={path: text})
    _follow_uses(module, base_dir, program, sink, stack=[_key(base_dir / Path(path).name)])
    return program


def load_file(path: str | Path, sink: DiagnosticSink) -> tuple[Program | None, dict[str, str]]:
    """Read and parse the file at `path`; returns the program and the sources read so far."""
    shown = str(path)
    sources: dict[str, str] = {}
    text = read_text(Path(path), shown, sink, None, sources)
    if text is None:
        return None, sources
    module, errors = parse(text, shown)
    sink.extend(errors)
    if module is None:
        return None, {shown: text}
    program = Program(module, sources={shown: text})
    _follow_uses(module, Path(path).parent, program, sink, stack=[_key(Path(path))])
    return program, program.sources


def _can_name_a_file(path: str) -> bool:
    """Whether `path` can be a file name here: not blank, no NUL, encodable (a lone surrogate,
    which a language client may send, is not)."""
    try:
        os.fsencode(path)
    except UnicodeEncodeError:
        return False
    return bool(path.strip()) and "\x00" not in path


def _key(path: Path) -> str:
    return os.path.normcase(os.path.realpath(path))


def _follow_uses(
    module: ast.Module,
    base_dir: Path,
    program: Program,
    sink: DiagnosticSink,
    stack: list[str],
    done: set[str] | None = None,
) -> None:
    done = set() if done is None else done
    for use in module.of_type(ast.UseDecl):
        if not _can_name_a_file(use.path.value):
            sink.error(
                module.path,
                use.path.span,
                "bad-path",
                "'use' needs the path of a .grace file",
                'e.g. use "common.grace"',
            )
            continue
        target = base_dir / use.path.value
        shown = os.path.normpath(os.path.join(os.path.dirname(module.path), use.path.value))
        key = _key(target)
        if key in stack:
            cycle = " → ".join([*(Path(k).name for k in stack[stack.index(key) :]), Path(key).name])
            sink.error(
                module.path,
                use.path.span,
                "use-cycle",
                f"'use' cycle: {cycle}",
                "a file cannot use itself, directly or through others",
            )
            continue
        if key in done:
            continue
        done.add(key)
        text = read_text(target, shown, sink, (module.path, use.path.span), program.sources)
        if text is None:
            continue
        program.sources[shown] = text
        used, errors = parse(text, shown)
        sink.extend(errors)
        if used is None:
            continue
        program.imported.extend(
            ImportedCriterion(d, shown) for d in used.of_type(ast.CriterionDecl)
        )
        _follow_uses(used, target.parent, program, sink, [*stack, key], done)
