"""`gracec init DIR`: copies of the shipped rules files, to edit and run as one's own."""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path
from typing import TextIO

from gracelang import shipped_rules
from gracelang.cli.registry import EXIT_OK, EXIT_RUNTIME, EXIT_USAGE, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", metavar="DIR", help="where the copies go (made if missing)")
    parser.add_argument(
        "--force", action="store_true", help="overwrite files of the same name in DIR"
    )


@command(
    "init",
    "copy the shipped rules into a folder to edit",
    "Copy every shipped rules file (`gracec rules` lists them) into DIR, keeping their names, "
    'so that they can be edited and run as your own: `use "common.grace"` finds the copy '
    "beside it. Files already in DIR are left alone, and the command refuses, unless --force.",
    _arguments,
    epilog="examples:\n  gracec init my_rules\n  gracec check my_rules/*.grace\n"
    "  gracec my_rules/handover.grace --scene shelf",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Copy the files; a DIR that holds any of them already is a usage error without --force."""
    source, target = shipped_rules.folder(), Path(args.folder)
    names = shipped_rules.files()
    if target.exists() and not target.is_dir():
        print(f"gracec init: error: '{target}' is a file, not a folder", file=err)
        return EXIT_USAGE
    taken = [name for name in names if (target / name).exists()]
    if taken and not args.force:
        listed = ", ".join(str(name) for name in taken)
        print(
            f"gracec init: error: '{target}' already holds {listed}; "
            "--force overwrites them, or give another folder",
            file=err,
        )
        return EXIT_USAGE
    try:
        for name in names:
            (target / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source / name, target / name)
    except OSError as e:
        print(f"gracec init: error: cannot write into '{target}': {e}", file=err)
        return EXIT_RUNTIME
    print(f"wrote {len(names)} files into {target}:", file=out)
    for name in names:
        print(f"  {target / name}", file=out)
    print(f"check them: gracec check {target}/*.grace", file=out)
    example = target / ("handover" + shipped_rules.SUFFIX)
    if example.is_file():
        print(f"run one: gracec {example} --scene shelf", file=out)
    return EXIT_OK
