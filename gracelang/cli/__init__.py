"""`gracec`: check, explain and run `.grace` rule hierarchies.

Exit codes (docs/architecture.md): 0 ok; 1 diagnostics in a `.grace` source; 2 command-line
usage or a bad parameter value; 3 runtime failure. The commands are the registry in
`cli/registry.py`; `COMMAND_MODULES` lists the modules that register them, in the order `--help`
shows them.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import os
import sys
from collections.abc import Sequence
from typing import NoReturn, TextIO

from gracelang import shipped_rules
from gracelang.cli.registry import (
    COMMANDS,
    EXIT_DIAGNOSTICS,
    EXIT_OK,
    EXIT_RUNTIME,
    EXIT_USAGE,
)
from gracelang.errors import GraceError, ParameterError

COMMAND_MODULES = (
    "run",
    "rank",
    "compare",
    "check",
    "fmt",
    "explain",
    "rules",
    "init",
    "test",
    "robots",
    "backends",
    "intent",
    "scene",
    "bench",
    "train",
    "lsp",
    "view",
    "serve",
)
DEFAULT_COMMAND = "run"  # `gracec RULES.grace --scene shelf`, `gracec handover --scene shelf`
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, as a shell reports a pipeline whose reader quit

__all__ = ["EXIT_DIAGNOSTICS", "EXIT_OK", "EXIT_RUNTIME", "EXIT_USAGE", "build_parser", "main"]

DESCRIPTION = """\
Compile ranked grasp criteria written in the .grace language and find grasps that satisfy them.

  gracec RULES.grace --scene NAME     perceive a scene, optimize grasps, execute them (= run)
  gracec handover --scene NAME        the same with a shipped rules file, named (gracec rules)
"""

EPILOG = """\
examples:
  gracec rules
  gracec robots
  gracec handover --scene shelf
  gracec init my_rules
  gracec check rules/*.grace
  gracec fmt --check rules/*.grace
  gracec explain rules/handover.grace
  gracec explain rules/handover.grace --emit ir
  gracec backends collision.boxes
  gracec intent "hand over the scissors"
  gracec scene shelf --check --png shelf.png
  gracec bench samples --seeds 3 --workers 2
  gracec compare rules/sce.grace rules/sec_ordered.grace --scene conflict_reach --execute
  gracec rules/handover.grace --scene shelf --samples 50 --seed 1
  gracec view runs/LAST --no-browser
  gracec rank rules/sec.grace --grasps grasps.yaml --scene shelf --refine --execute

Each command has its own --help. Wherever a command takes a rules file, a name from
`gracec rules` (handover, sec, ...) stands for the shipped file.
exit codes: 0 ok, 1 problems in a .grace file, 2 bad command line or parameter value,
3 runtime failure. The language reference is docs/language.md.
"""


class _Parser(argparse.ArgumentParser):
    """argparse that raises instead of exiting, so `main` can return exit codes."""

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        raise _UsageError(f"{self.prog}: error: {message}")


class _UsageError(Exception):
    pass


def _load_commands() -> None:
    for name in COMMAND_MODULES:
        importlib.import_module(f"gracelang.cli.{name}")


def build_parser() -> argparse.ArgumentParser:
    _load_commands()
    listing = "\n".join(f"  gracec {c.name:<28} {c.help}" for c in COMMANDS.values())
    parser = _Parser(
        prog="gracec",
        description=DESCRIPTION + "\ncommands:\n" + listing,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for c in COMMANDS.values():
        sub = subparsers.add_parser(
            c.name,
            help=c.help,
            description=c.description,
            epilog=c.epilog or None,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        c.add_arguments(sub)
    return parser


def main(
    argv: Sequence[str] | None = None, stdout: TextIO | None = None, stderr: TextIO | None = None
) -> int:
    """Entry point; returns the exit code (tests call it directly)."""
    out, err = stdout or sys.stdout, stderr or sys.stderr
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    if args_list and args_list[0] not in COMMANDS and not args_list[0].startswith("-"):
        meant = _mistyped_command(args_list[0])
        if meant is not None:
            print(
                f"gracec: error: '{args_list[0]}' is no command, rules file or shipped rules "
                f"name; did you mean '{meant}'? (gracec --help lists the commands)",
                file=err,
            )
            return EXIT_USAGE
        args_list.insert(0, DEFAULT_COMMAND)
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
    try:
        return int(COMMANDS[args.command].run(args, out, err))
    except ParameterError as e:
        print(f"gracec: error: {e}", file=err)
        return EXIT_USAGE
    except GraceError as e:
        print(f"gracec: error: {e}", file=err)
        return EXIT_RUNTIME
    except KeyboardInterrupt:
        print("gracec: interrupted", file=err)
        return 130
    except BrokenPipeError:  # `gracec ... | head`: the reader stopped reading; say nothing more
        _silence_stdout()
        return EXIT_BROKEN_PIPE


def _mistyped_command(word: str) -> str | None:
    """The command `word` is a typo of, when it names no rules file and is nearer a command
    than any shipped rules name; None when it is for the default command to read as rules."""
    if shipped_rules.find(word) is not None or word.endswith(shipped_rules.SUFFIX) or "/" in word:
        return None
    near = difflib.get_close_matches(word, [*COMMANDS, *shipped_rules.names()], n=1)
    return near[0] if near and near[0] in COMMANDS else None


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
