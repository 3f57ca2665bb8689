"""`gracec`: check, explain and run `.grace` rule hierarchies.

Exit codes (DESIGN.md §7): 0 ok; 1 diagnostics in a `.grace` source; 2 command-line usage;
3 runtime failure.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import TextIO

from gracelang.errors import GraceError

EXIT_OK, EXIT_DIAGNOSTICS, EXIT_USAGE, EXIT_RUNTIME = 0, 1, 2, 3
SUBCOMMANDS = ("check", "explain", "backends", "intent", "scene", "bench", "run")

DESCRIPTION = """\
Compile ranked grasp criteria written in the .grace language and find grasps that satisfy them.

  gracec RULES.grace --scene NAME     perceive a scene, optimize grasps, execute them (= run)
  gracec check FILE...                check files; print every problem with its line and column
  gracec explain FILE                 show the levels, the utility U and each criterion's
                                      parameters in SI units
  gracec backends [NAME]              list the criterion backends and their parameters
  gracec intent "SENTENCE"            read the task a sentence asks for, as JSON
  gracec scene NAME|PATH [--png FILE] validate a scene file and render it, with grasps
  gracec bench EXPERIMENT             rerun the paper's experiments (samples, ablation,
                                      optimizer, priorities, steps) in parallel, resumably
"""

EPILOG = """\
examples:
  gracec check rules/*.grace
  gracec explain rules/handover.grace
  gracec explain rules/handover.grace --emit ir
  gracec backends collision.boxes
  gracec intent "hand over the scissors"
  gracec scene shelf --check --png shelf.png --grasps runs/LAST/grasps.npz
  gracec bench samples --seeds 3 --workers 2
  gracec rules/handover.grace --scene shelf --samples 50 --seed 1

exit codes: 0 ok, 1 problems in a .grace file, 2 bad command line, 3 runtime failure.
The language reference is docs/language.md.
"""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so `main` can return exit codes."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        raise _UsageError(f"{self.prog}: error: {message}")


class _UsageError(Exception):
    pass


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="gracec",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    check = commands.add_parser(
        "check",
        help="check .grace files",
        description="Check .grace files and report every problem.",
    )
    check.add_argument("files", nargs="+", metavar="FILE")
    check.add_argument("--strict", action="store_true", help="treat warnings as errors")
    check.add_argument("--quiet", "-q", action="store_true", help="print only problems")

    explain = commands.add_parser(
        "explain",
        help="explain a compiled hierarchy",
        description="Show what a .grace file compiles to.",
    )
    explain.add_argument("file", metavar="FILE")
    explain.add_argument(
        "--emit",
        choices=("explain", "ast", "ir", "json"),
        default="explain",
        help="what to print: the explanation (default), the AST with spans, "
        "the lowered IR, or the canonical JSON",
    )

    backends = commands.add_parser(
        "backends",
        help="list criterion backends",
        description="List the registered criterion backends.",
    )
    backends.add_argument("name", nargs="?", help="show one backend's parameters in full")

    intent = commands.add_parser(
        "intent",
        help="read the task a sentence asks for",
        description="Read the task (use, handover), the object and a confidence from a "
        "sentence, with the words that decided it; an unclear or unsupported sentence gives "
        "task null and the reason.",
    )
    intent.add_argument("sentence", metavar="SENTENCE")
    intent.add_argument(
        "--method",
        choices=("parser", "embedding"),
        default="parser",
        help="the transparent lexicon parser (default) or the optional "
        "sentence-embedding matcher (pip install 'gracelang[intent-embed]')",
    )

    scene = commands.add_parser(
        "scene",
        help="validate and render a scene",
        description="Validate a scene (built-in name or .toml path): its form, then in "
        "simulation whether it settles, the robot is clear and the targets are seen. "
        "Optionally render it to a PNG with grasps coloured by score (red low, blue high).",
    )
    scene.add_argument("scene", metavar="NAME|PATH")
    scene.add_argument("--png", help="write a picture of the scene here")
    scene.add_argument("--grasps", help="grasps.npz of a run (transforms, utility) to draw")
    scene.add_argument(
        "--check",
        action="store_true",
        help="also build it: does it settle, is the robot clear, are the targets seen",
    )

    _add_bench_parser(commands)
    _add_run_parser(commands)
    return parser


def _add_bench_parser(commands: argparse._SubParsersAction) -> None:
    bench = commands.add_parser(
        "bench",
        help="rerun the paper's experiments",
        description="Run (or resume) one of the paper's experiments: trials are appended to a "
        "results file as they finish, then a markdown table and PNG plots are written. See "
        "docs/experiments.md.",
    )
    bench.add_argument(
        "experiment", choices=("samples", "ablation", "optimizer", "priorities", "steps")
    )
    bench.add_argument("--scenes", nargs="+", help="default: the experiment's (shelf, diner)")
    bench.add_argument("--targets", nargs="+", help="target objects (default: every target)")
    bench.add_argument("--seeds", type=int, help="seeds 0..N-1 (default: the experiment's)")
    bench.add_argument("--workers", type=int, default=1, help="local worker processes")
    bench.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run on Ray: 'local' or a cluster address (pip install 'gracelang[ray]')",
    )
    bench.add_argument("--out", help="results folder (default: bench/EXPERIMENT)")
    bench.add_argument("--rules", help="one rules file instead of the experiment's")
    bench.add_argument(
        "--without",
        nargs="+",
        default=(),
        metavar="CRITERION",
        help="drop these criteria from every hierarchy",
    )
    bench.add_argument("--methods", nargs="+", metavar="LABEL", help="only these methods")
    bench.add_argument("--top", type=int, help="grasps executed per trial (default: 10)")
    bench.add_argument("--retry-failed", action="store_true", help="rerun failed trials")


def _add_run_parser(commands: argparse._SubParsersAction) -> None:
    run = commands.add_parser(
        "run",
        help="perceive, optimize and execute (the default command)",
        description="Perceive a scene, optimize grasps against RULES.grace, execute the best.",
        epilog="example: gracec rules/handover.grace --scene shelf --say 'hand over the scissors'",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    run.add_argument("rules", metavar="RULES.grace")
    run.add_argument(
        "--scene",
        required=True,
        help="built-in scene (shelf, diner, box, bowl) or a path to a scene .toml file",
    )
    run.add_argument("--object", help="target object in the scene (default: the scene's)")
    run.add_argument("--say", help='what the user wants, e.g. "hand over the scissors"')
    run.add_argument(
        "--method",
        choices=("grace", "filter", "es", "gradient"),
        help="optimizer (default: the file's optimize block, else grace)",
    )
    run.add_argument("--samples", type=int, help="grasps drawn from the sampler (R)")
    run.add_argument("--steps", type=int, help="outer iterations (T)")
    run.add_argument("--inner-steps", type=int, help="gradient steps per child (K)")
    run.add_argument("--seed", type=int, help="random seed (default: 0)")
    run.add_argument("--top", type=int, help="best grasps to execute (default: 10)")
    run.add_argument("--no-execute", action="store_true", help="optimize only")
    run.add_argument("--out", help="run folder (default: a new folder under runs/)")


def main(
    argv: Sequence[str] | None = None, stdout: TextIO | None = None, stderr: TextIO | None = None
) -> int:
    """Entry point; returns the exit code (tests call it directly)."""
    out, err = stdout or sys.stdout, stderr or sys.stderr
    args_list = list(sys.argv[1:] if argv is None else argv)
    if args_list and args_list[0] not in SUBCOMMANDS and not args_list[0].startswith("-"):
        args_list.insert(0, "run")  # `gracec RULES.grace --scene shelf`
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except _UsageError as e:
        print(e, file=err)
        return EXIT_USAGE
    except SystemExit as e:  # --help
        return int(e.code or 0)
    if args.version:
        from gracelang import __version__

        print(f"gracec {__version__}", file=out)
        return EXIT_OK
    if args.command is None:
        parser.print_help(out)
        return EXIT_USAGE
    from gracelang import commands

    handler = getattr(commands, f"cmd_{args.command}")
    try:
        return int(handler(args, out, err))
    except GraceError as e:
        print(f"gracec: error: {e}", file=err)
        return EXIT_RUNTIME
    except KeyboardInterrupt:
        print("gracec: interrupted", file=err)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
