"""`gracec backends [NAME]`: the criterion backends and their parameters (data, no torch)."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, EXIT_USAGE, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", nargs="?", help="show one backend's parameters in full")


@command(
    "backends",
    "list criterion backends",
    "List the registered criterion backends, or one backend's parameters with their kind, "
    "unit, default and range.",
    _arguments,
    epilog="example: gracec backends collision.boxes",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.compiler.frontend import default_backends
    from gracelang.lang.values import suggest

    backends = default_backends()
    names = list(backends.names())
    if args.name:
        schema = backends.schema(args.name)
        if schema is None:
            guess = suggest(args.name, names)
            tip = f"; did you mean '{guess}'?" if guess else ""
            print(
                f"gracec: error: no criterion backend '{args.name}'{tip} "
                f"available: {', '.join(names)}",
                file=err,
            )
            return EXIT_USAGE
        print(f"{schema.name}: {schema.doc}", file=out)
        for p in schema.params:
            unit = {"length": " [m]", "angle": " [rad]"}.get(p.kind, "")
            default = "required" if p.required else f"default {p.default!r}"
            default = f"default: {p.unset}" if p.default is None and p.unset else default
            print(
                f"  {p.name:<16} {p.kind}{unit}, {default}, {p.describe_range()}: {p.doc}", file=out
            )
        return EXIT_OK
    for name in names:
        schema = backends.schema(name)
        print(f"{name:<22} {schema.doc if schema else ''}", file=out)
    for name in names:
        reason = backends.unavailable_reason(name)
        if reason:
            print(f"{name:<22} unavailable: {reason}", file=err)
    return EXIT_OK
