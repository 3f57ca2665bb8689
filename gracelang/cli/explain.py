"""`gracec explain FILE [--emit ...]`: what a file compiles to."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.common import report_diagnostics
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, command
from gracelang.cli.rules_argument import analyze_rules


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "file", metavar="FILE", help="a .grace path, or a shipped rules name (handover)"
    )
    parser.add_argument(
        "--emit",
        choices=("explain", "ast", "ir", "json"),
        default="explain",
        help="what to print: the explanation (default), the AST with spans, "
        "the lowered IR, or the canonical JSON",
    )


@command(
    "explain",
    "explain a compiled hierarchy",
    "Show what a .grace file compiles to: the levels, the utility U with its weights, the "
    "lower bound L and each criterion's parameters in SI units.",
    _arguments,
    epilog="examples:\n  gracec explain rules/handover.grace\n  gracec explain handover\n"
    "  gracec explain rules/handover.grace --emit ir",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.compiler import explain as dumps

    path, analysis = analyze_rules(args.file)
    report_diagnostics(analysis, err)
    if args.emit == "ast":
        from gracelang.lang.diagnostics import DiagnosticSink
        from gracelang.lang.loader import load_file
        from gracelang.lang.printer import dump_ast

        program, _ = load_file(path, DiagnosticSink())
        if program is None:
            return EXIT_DIAGNOSTICS
        print(dump_ast(program.main), file=out)
        return EXIT_OK if analysis.ok else EXIT_DIAGNOSTICS
    if analysis.spec is None:
        return EXIT_DIAGNOSTICS
    render = {"explain": dumps.explain, "ir": dumps.ir_text, "json": dumps.canonical_json}
    print(render[args.emit](analysis.spec), file=out)
    return EXIT_OK
