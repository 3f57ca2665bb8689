"""`gracec fmt [--check] [--diff] FILE...`: rewrite `.grace` files in the canonical layout.

Files are rewritten in place only when the layout changes, atomically (a temporary file in the
same folder, then `os.replace`), so an interrupted run never leaves half a file. `--check` and
`--diff` write nothing and exit 1 when a file would change, as `ruff format` does; `-` reads
stdin and writes the formatted text to stdout. A file that does not parse is left untouched and
its diagnostics are printed as `gracec check` prints them (exit 1); a missing file, a folder or
a special file is a usage error (exit 2).
"""

from __future__ import annotations

import argparse
import difflib
import os
import re
import stat
import sys
import tempfile
from pathlib import Path
from typing import TextIO

from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, EXIT_RUNTIME, EXIT_USAGE, command

STDIN = "-"


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE", help="a .grace file, or - for stdin")
    parser.add_argument(
        "--check",
        action="store_true",
        help="write nothing; exit 1 listing the files that would change",
    )
    parser.add_argument(
        "--diff", action="store_true", help="write nothing; print a unified diff of the changes"
    )


@command(
    "fmt",
    "format .grace files",
    "Rewrite .grace files in the one canonical layout (aligned criteria, one statement a line, "
    "arguments wrapped at 100 columns), keeping every comment. The compiled hierarchy is the "
    "same before and after.",
    _arguments,
    epilog="examples:\n  gracec fmt rules/*.grace\n  gracec fmt --check rules/*.grace\n"
    "  gracec fmt - < rules/sec.grace",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Format every file; the exit code is the worst of them (0 < 1 diagnostics < 2 usage)."""
    worst = EXIT_OK
    for path in args.files:
        worst = max(worst, _format_one(path, args, out, err))
    return worst


def _format_one(path: str, args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.errors import GraceSyntaxError
    from gracelang.lang.diagnostics import render_all
    from gracelang.lang.formatter import format_source

    shown = "<stdin>" if path == STDIN else path
    text = _read_stdin(err) if path == STDIN else _read_file(path, err)
    if isinstance(text, int):
        return text
    try:
        formatted = format_source(text, shown)
    except GraceSyntaxError as e:
        print(render_all(e.diagnostics, e.sources), file=err)
        return EXIT_DIAGNOSTICS
    changed = formatted != text
    if args.diff and changed:
        out.write(_unified_diff(text, formatted, shown))
    if args.check or args.diff:
        if changed and not args.diff:
            print(f"would reformat {shown}", file=out)
        return EXIT_DIAGNOSTICS if changed else EXIT_OK
    if path == STDIN:
        _write_stdout(formatted, out)
    elif changed:
        try:
            _replace(Path(path), formatted)
        except OSError as e:
            print(f"gracec fmt: error: cannot write '{path}': {e.strerror or e}", file=err)
            return EXIT_RUNTIME
        print(f"reformatted {shown}", file=out)
    return EXIT_OK


def _read_stdin(err: TextIO) -> str | int:
    from gracelang.lang.ast import Span
    from gracelang.lang.diagnostics import Diagnostic

    stream = sys.stdin
    data = stream.buffer.read() if hasattr(stream, "buffer") else stream.read().encode("utf-8")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        message = f"<stdin> is not UTF-8 text (byte 0x{data[e.start]:02x} at offset {e.start})"
        diagnostic = Diagnostic("<stdin>", Span.point(line), "error", "not-utf8", message)
        print(diagnostic.render(None), file=err)
        return EXIT_DIAGNOSTICS


def _read_file(path: str, err: TextIO) -> str | int:
    """The file's text, or an exit code after saying why there is none."""
    from gracelang.lang.diagnostics import DiagnosticSink, render_all
    from gracelang.lang.loader import read_text

    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError) as e:
        reason = "no such file" if isinstance(e, FileNotFoundError) else str(e)
        print(f"gracec fmt: error: cannot read '{path}': {reason}", file=err)
        return EXIT_USAGE
    if not stat.S_ISREG(mode):
        kind = "a folder" if stat.S_ISDIR(mode) else "not a regular file"
        print(f"gracec fmt: error: '{path}' is {kind}; give .grace files", file=err)
        return EXIT_USAGE
    sink, sources = DiagnosticSink(), dict[str, str]()
    text = read_text(Path(path), path, sink, None, sources)
    if text is None:  # not UTF-8, or unreadable: a diagnostic like `gracec check` prints
        print(render_all(sink.items, sources), file=err)
        return EXIT_DIAGNOSTICS
    return text


def _replace(path: Path, text: str) -> None:
    """Write `text` over the file at `path` (through symlinks) in one step, mode kept."""
    target = Path(os.path.realpath(path))
    mode = stat.S_IMODE(target.stat().st_mode)
    fd, temp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(text.encode("utf-8"))
        os.chmod(temp, mode)
        os.replace(temp, target)
    except BaseException:
        os.unlink(temp)
        raise


def _write_stdout(text: str, out: TextIO) -> None:
    """The exact UTF-8 bytes when `out` is a real stream (no locale encoding, no newline change)."""
    buffer = getattr(out, "buffer", None)
    if buffer is None:
        out.write(text)
        return
    out.flush()
    buffer.write(text.encode("utf-8"))
    buffer.flush()


def _unified_diff(before: str, after: str, shown: str) -> str:
    def lines(text: str) -> list[str]:
        return re.findall(r"[^\n]*\n|[^\n]+$", text)  # split on \n only, as the parser does

    diff = difflib.unified_diff(lines(before), lines(after), shown, f"{shown} (formatted)")
    return "".join(d if d.endswith("\n") else d + "\n\\ No newline at end of file\n" for d in diff)
