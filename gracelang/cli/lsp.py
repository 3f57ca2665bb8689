"""`gracec lsp [--stdio | --tcp --host H --port P]`: the language server for editors."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--stdio", action="store_true", help="talk over stdin/stdout (the default)")
    mode.add_argument("--tcp", action="store_true", help="listen on a TCP port instead")
    parser.add_argument("--host", default="127.0.0.1", help="TCP host (default 127.0.0.1)")
    parser.add_argument("--port", type=int, default=2087, help="TCP port (default 2087)")


@command(
    "lsp",
    "the language server for editors",
    "Start the .grace language server (diagnostics, hover, completion, go to definition, "
    "formatting). Editors start it as `gracec lsp --stdio`; see editors/README.md.",
    _arguments,
    epilog="example: gracec lsp --tcp --port 2087",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    from gracelang.lsp import build_server

    server = build_server()
    if args.tcp:
        import logging

        # pygls ends a TCP session's `exit` with sys.exit inside asyncio's connection callback,
        # which asyncio logs as a traceback; that exit is the normal end here.
        logging.getLogger("asyncio").addFilter(
            lambda record: not (record.exc_info and record.exc_info[0] is SystemExit)
        )
        print(f"gracec lsp: listening on {args.host}:{args.port}", file=err)
        server.start_tcp(args.host, args.port)
    else:
        server.start_io()
    return EXIT_OK
