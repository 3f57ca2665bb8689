"""`gracec serve [--host 127.0.0.1 --port 8642]`: answer grasp requests from a warm process."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, EXIT_USAGE, command

DEFAULT_PORT = 8642


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to bind (default: loopback only)"
    )
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (0: any free)")
    parser.add_argument(
        "--rules-dir",
        default="rules",
        help="the only folder requests may read rules (and their `use`d files) and scenes from",
    )
    parser.add_argument("--verbose", action="store_true", help="log every request on stderr")


@command(
    "serve",
    "serve grasp requests over HTTP",
    "Keep compiled hierarchies, backends and perceived scenes loaded and answer POST /grasps "
    "requests (rules, context, method overrides, seed) with ranked grasps as JSON; one request "
    "at a time. Message format: docs/service.md.",
    _arguments,
    epilog="example: gracec serve --port 8642 --rules-dir rules",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Serve until interrupted (Ctrl-C)."""
    from gracelang.cli.common import one_torch_thread
    from gracelang.service import GraspService, RequestError, make_server

    try:
        service = GraspService(args.rules_dir)
        server = make_server(service, args.host, args.port)
    except (RequestError, OSError) as e:
        print(f"gracec serve: {e}", file=err)
        return EXIT_USAGE
    one_torch_thread()
    server.verbose = args.verbose
    port = server.server_address[1]
    print(
        f"serving {service.root} on http://{args.host}:{port} (POST /grasps, GET /health)", file=out
    )
    out.flush()
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return EXIT_OK
