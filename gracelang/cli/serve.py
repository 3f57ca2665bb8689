"""`gracec serve [--host 127.0.0.1 --port 8642 --workers N --limits ...]`: answer grasp requests
from warm processes."""

from __future__ import annotations

import argparse
import signal
from typing import Any, TextIO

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
    parser.add_argument(
        "--workers",
        type=int,
        help="worker processes, each warm with its own caches, behind one listener "
        "(default: none, one request at a time in this process)",
    )
    parser.add_argument(
        "--limits",
        default="",
        help="the caps on a request, NAME=VALUE,...: samples (5000), pool (10000), "
        "pool_max (10000), steps (100), deadline (30 s), batch (16), trajectories (10); above "
        "one: 422",
    )
    parser.add_argument("--verbose", action="store_true", help="log every request on stderr")


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt  # SIGTERM stops the service as Ctrl-C does


@command(
    "serve",
    "serve grasp requests over HTTP",
    "Keep compiled hierarchies, backends and perceived scenes loaded and answer POST /grasps "
    "requests (rules, context or a batch of them, method overrides, seed, deadline) with ranked "
    "grasps as JSON; one request at a time, or --workers processes side by side. Message "
    "format: docs/service.md.",
    _arguments,
    epilog="example: gracec serve --port 8642 --rules-dir rules --workers 2",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Serve until interrupted (Ctrl-C or SIGTERM)."""
    from gracelang.cli.common import one_torch_thread
    from gracelang.service import (
        GraspService,
        Limits,
        RequestError,
        WorkerPool,
        make_pool_server,
        make_server,
    )

    if args.workers is not None and args.workers < 1:
        print("gracec serve: --workers must be at least 1", file=err)
        return EXIT_USAGE
    pool = None
    try:
        limits = Limits.parse(args.limits)
        service = GraspService(args.rules_dir, limits)
        if args.workers is None:
            server: Any = make_server(service, args.host, args.port)
        else:
            pool = WorkerPool(service.root, limits, args.workers)
            server = make_pool_server(pool, args.host, args.port)
    except (RequestError, OSError, ValueError, RuntimeError) as e:
        if pool is not None:
            pool.close()
        print(f"gracec serve: {e}", file=err)
        return EXIT_USAGE
    one_torch_thread()
    signal.signal(signal.SIGTERM, _interrupt)
    server.verbose = args.verbose
    port = server.server_address[1]
    how = "one request at a time" if pool is None else f"{args.workers} workers"
    print(
        f"serving {service.root} on http://{args.host}:{port} (POST /grasps, GET /health), {how}",
        file=out,
    )
    out.flush()
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
        if pool is not None:
            pool.close()
    return EXIT_OK
