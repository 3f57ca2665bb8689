"""`gracec compare A.grace B.grace --scene NAME`: one world, one set of samples, two hierarchies."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from gracelang import shipped_rules
from gracelang.cli.common import add_robot, executes, one_torch_thread, report_diagnostics
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, command
from gracelang.cli.run import OPTIMIZER_FLAGS
from gracelang.compiler.frontend import analyze_file
from gracelang.schema.check import check_values
from gracelang.schema.methods import METHODS, method_owner


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rules_a", metavar="A.grace")
    parser.add_argument("rules_b", metavar="B.grace")
    parser.add_argument("--scene", required=True, help="built-in scene or a scene .toml file")
    parser.add_argument("--object", help="target object in the scene (default: the scene's)")
    parser.add_argument(
        "--method",
        choices=tuple(METHODS),
        help="optimizer (default: A's optimize block, else grace)",
    )
    for name, help_text in OPTIMIZER_FLAGS.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=int, help=help_text)
    parser.add_argument("--top", type=int, default=10, help="grasps compared per side")
    parser.add_argument(
        "--execute",
        action=argparse.BooleanOptionalAction,
        default=False,
        help="execute the top grasps of both sides in the same world",
    )
    parser.add_argument("--no-render", action="store_true", help="skip compare.png")
    add_robot(parser)
    parser.add_argument("--emit", choices=("text", "json"), default="text", help="output format")
    parser.add_argument("--out", help="folder (default: a new folder under runs/)")


@command(
    "compare",
    "two hierarchies on the same world and samples",
    "Build and perceive the scene once, draw the initial grasps once, and optimize them under "
    "A.grace and under B.grace with the same seed and parameters. Prints the top grasps side by "
    "side (U, p per criterion, levels, held part, outcome), how far they moved, which level "
    "each gives up and why; writes compare.json, compare.png and a/, b/ run folders.",
    _arguments,
    epilog="example: gracec compare rules/sce.grace rules/sec_ordered.grace "
    "--scene conflict_reach --execute",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Compile both files, check the flags, then compare."""
    args.rules_a, args.rules_b = map(shipped_rules.resolve, (args.rules_a, args.rules_b))
    analyses = [analyze_file(path) for path in (args.rules_a, args.rules_b)]
    for analysis in analyses:
        report_diagnostics(analysis, err)
    specs = [a.spec for a in analyses if a.spec is not None]
    if len(specs) < 2:
        return EXIT_DIAGNOSTICS
    given = {name: getattr(args, name) for name in OPTIMIZER_FLAGS}
    given = {k: v for k, v in given.items() if v is not None}
    for spec in specs:  # ParameterError (exit 2) names the method and the parameter
        method = args.method or spec.optimize.method
        check_values(METHODS[method], given, method_owner(method))

    from gracelang.explanation.compare_text import comparison_text
    from gracelang.runner import CompareRequest, Display, run_compare

    one_torch_thread()
    request = CompareRequest(
        rules=(Path(args.rules_a), Path(args.rules_b)),
        scene=args.scene,
        target=args.object,
        method=args.method,
        overrides=given,
        top=args.top,
        execute=executes(args.robot, args.execute, err),
        out=Path(args.out) if args.out else None,
        render=not args.no_render,
        robot=args.robot,
    )
    comparison = run_compare(request, Display(err))
    print(comparison.to_json() if args.emit == "json" else comparison_text(comparison), file=out)
    return EXIT_OK
