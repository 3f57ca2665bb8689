"""The commands of `gracec` as a registry: each module of `gracelang.cli` registers one.

A command is its name, a one-line help, the function that adds its arguments and the function
that runs it. `gracec --help` lists the registry, so adding a command is one new module and one
line in `COMMAND_MODULES` (cli/__init__.py). Command modules import only argparse and light
schema data at module level; the work is imported inside `run`, so `--help` stays instant.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass
from typing import TextIO

EXIT_OK, EXIT_DIAGNOSTICS, EXIT_USAGE, EXIT_RUNTIME = 0, 1, 2, 3
EXIT_REFUSED = 4  # grasps were found, but none reaches `--min-level`: nothing was executed

Run = Callable[[argparse.Namespace, TextIO, TextIO], int]
AddArguments = Callable[[argparse.ArgumentParser], None]


@dataclass(frozen=True)
class Command:
    name: str
    help: str  # one line for `gracec --help`
    description: str  # the paragraph at the top of `gracec NAME --help`
    add_arguments: AddArguments
    run: Run
    epilog: str = ""  # examples shown under `gracec NAME --help`


COMMANDS: dict[str, Command] = {}


def command(
    name: str, help: str, description: str, add_arguments: AddArguments, epilog: str = ""
) -> Callable[[Run], Run]:
    """Register the decorated `run(args, out, err) -> exit code` as `gracec NAME`."""

    def decorate(run: Run) -> Run:
        if name in COMMANDS:
            raise ValueError(f"command {name!r} is registered twice")
        COMMANDS[name] = Command(name, help, description, add_arguments, run, epilog)
        return run

    return decorate
