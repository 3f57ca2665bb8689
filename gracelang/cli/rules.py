"""`gracec rules`: the shipped rules files, each with its levels and what it is for."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TextIO

from gracelang import shipped_rules
from gracelang.cli.registry import EXIT_OK, command
from gracelang.compiler.frontend import analyze_file


def _arguments(parser: argparse.ArgumentParser) -> None:
    """No options: the listing is the whole command."""


@command(
    "rules",
    "list the shipped rules files",
    "List the rules files that come with gracelang: each one's name, its levels from the first "
    "(highest priority) to the last, and the first line of its comment. Any command that takes "
    "a rules file takes such a name in place of a path; `gracec init DIR` copies the files to "
    "edit.",
    _arguments,
    epilog="examples:\n  gracec rules\n  gracec handover --scene shelf\n  gracec check handover\n"
    "  gracec init my_rules && gracec check my_rules/*.grace",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """One entry per shipped file: name and levels on one line, the description under them."""
    folder = shipped_rules.folder()
    names = shipped_rules.names()
    width = max(map(len, names), default=0) + 2
    print(f"shipped rules in {folder} (`gracec init DIR` copies them to edit):", file=out)
    for name in names:
        path = folder / (name + shipped_rules.SUFFIX)
        print(f"  {name:<{width}}{_levels(path)}", file=out)
        description = _description(path)
        if description:
            print(f"  {'':<{width}}{description}", file=out)
    print("a name stands for its file in any command: gracec handover --scene shelf", file=out)
    return EXIT_OK


def _levels(path: Path) -> str:
    """`stable > reachable & clear > handover`: the levels by priority, criteria within one."""
    spec = analyze_file(path).spec
    if spec is None:
        return f"(has errors: gracec check {path.stem})"
    return " > ".join(" & ".join(level.names) for level in spec.levels)


def _description(path: Path) -> str:
    """The file's first comment line, without the `rules/NAME.grace — ` that opens it."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            text = line.lstrip("#").strip()
            head, dash, rest = text.partition(" — ")
            return rest.strip() if dash and head.endswith(shipped_rules.SUFFIX) else text
        if line.strip():
            return ""
    return ""
