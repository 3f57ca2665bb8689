"""`gracec check FILE...`: every problem of every file, then the exit code."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.common import report_diagnostics
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, command
from gracelang.compiler.frontend import analyze_file


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE")
    parser.add_argument("--strict", action="store_true", help="treat warnings as errors")
    parser.add_argument("--quiet", "-q", action="store_true", help="print only problems")


@command(
    "check",
    "check .grace files",
    "Check .grace files and report every problem, with its line, column and a hint.",
    _arguments,
    epilog="example: gracec check rules/*.grace",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check every file; all problems of all files are printed before the exit code is set."""
    failed = False
    for path in args.files:
        analysis = analyze_file(path)
        report_diagnostics(analysis, err)
        warned = any(d.severity == "warning" for d in analysis.diagnostics)
        failed |= not analysis.ok or (args.strict and warned)
        if analysis.spec is not None and not args.quiet:
            spec = analysis.spec
            print(
                f"{path}: ok ({spec.n_levels} level{'s' * (spec.n_levels != 1)}, "
                f"{len(spec.criteria)} criteri{'a' if len(spec.criteria) != 1 else 'on'})",
                file=out,
            )
    return EXIT_DIAGNOSTICS if failed else EXIT_OK
