"""`gracec check FILE...`: every problem of every file, then the exit code.

`--format json` prints one JSON document on stdout instead (`diagnostics_json`, documented in
docs/language.md), for editors and CI; the exit code is the same as for text.
"""

from __future__ import annotations

import argparse
import json
from typing import TextIO

from gracelang.cli.common import report_diagnostics
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, command
from gracelang.cli.rules_argument import analyze_rules
from gracelang.compiler.frontend import Analysis
from gracelang.lang.diagnostics import diagnostics_json


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "files", nargs="+", metavar="FILE", help="a .grace path, or a shipped rules name (handover)"
    )
    parser.add_argument("--strict", action="store_true", help="treat warnings as errors")
    parser.add_argument("--quiet", "-q", action="store_true", help="print only problems")
    parser.add_argument(
        "--format",
        choices=("text", "json"),
        default="text",
        help="text for people (default), json for editors and CI (one document on stdout)",
    )


@command(
    "check",
    "check .grace files",
    "Check .grace files and report every problem, with its line, column and a hint. A FILE "
    "that is no path names a shipped rules file (`gracec rules` lists them).",
    _arguments,
    epilog="examples: gracec check rules/*.grace\n"
    "          gracec check handover\n"
    "          gracec check --format json rules/*.grace",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Check every file; all problems of all files are printed before the exit code is set."""
    files = []
    for argument in args.files:
        path, analysis = analyze_rules(argument)
        files.append((path, _passes(analysis, args.strict), analysis.diagnostics))
        if args.format == "text":
            _report_text(path, analysis, args.quiet, out, err)
    if args.format == "json":
        # ASCII (\u escapes): any stdout encoding takes it, and a path's undecodable bytes too
        print(json.dumps(diagnostics_json(files), indent=2), file=out)
    return EXIT_OK if all(ok for _, ok, _ in files) else EXIT_DIAGNOSTICS


def _passes(analysis: Analysis, strict: bool) -> bool:
    warned = any(d.severity == "warning" for d in analysis.diagnostics)
    return analysis.ok and not (strict and warned)


def _report_text(path: str, analysis: Analysis, quiet: bool, out: TextIO, err: TextIO) -> None:
    report_diagnostics(analysis, err)
    if analysis.spec is not None and not quiet:
        spec = analysis.spec
        print(
            f"{path}: ok ({spec.n_levels} level{'s' * (spec.n_levels != 1)}, "
            f"{len(spec.criteria)} criteri{'a' if len(spec.criteria) != 1 else 'on'})",
            file=out,
        )
