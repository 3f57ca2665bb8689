"""`gracec serve [--host 127.0.0.1 --port 8642 --workers N --ray local|ADDRESS --limits ...]`:
answer grasp requests from warm processes, on this machine or as replicas on a Ray cluster."""

from __future__ import annotations

import argparse
import signal
from pathlib import Path
from typing import Any, TextIO

from gracelang.cli.registry import EXIT_OK, EXIT_RUNTIME, EXIT_USAGE, command

DEFAULT_PORT = 8642


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to bind (default: loopback only)"
    )
    parser.add_argument("--port", type=int, default=DEFAULT_PORT, help="TCP port (0: any free)")
    parser.add_argument(
        "--rules-dir",
        help="the only folder requests may read rules (and their `use`d files) and scenes from "
        "(default: ./rules where there is one, as `gracec init` makes it, else the shipped rules)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        help="worker processes, each warm with its own caches, behind one listener "
        "(default: none, one request at a time in this process); with --ray, the replicas "
        "(default 1)",
    )
    parser.add_argument(
        "--ray",
        metavar="local|ADDRESS",
        help="serve from Ray Serve replicas on the cluster at ADDRESS (`ray start --head`'s "
        "address), or on a Ray instance started here (local); pip install 'gracelang[serve]'",
    )
    parser.add_argument(
        "--autoscale",
        type=int,
        metavar="MAX",
        default=1,
        help="with --ray: each replica's deployment grows to MAX replicas while requests queue "
        "for it and shrinks back to one when idle (Ray Serve's autoscaler; default 1: fixed)",
    )
    parser.add_argument(
        "--limits",
        default="",
        help="the caps on a request, NAME=VALUE,...: samples (5000), pool (10000), "
        "pool_max (10000), steps (100), deadline (30 s), batch (16), trajectories (10); above "
        "one: 422",
    )
    parser.add_argument("--verbose", action="store_true", help="log every request on stderr")


def rules_dir(given: str | None) -> str:
    """The folder to serve: `given`, else ./rules where there is one, else the shipped rules
    (so that `gracec serve` answers outside a project too)."""
    if given is not None:
        return given
    from gracelang import shipped_rules

    return "rules" if Path("rules").is_dir() else str(shipped_rules.folder())


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt  # SIGTERM stops the service as Ctrl-C does


@command(
    "serve",
    "serve grasp requests over HTTP",
    "Keep compiled hierarchies, backends and perceived scenes loaded and answer POST /grasps "
    "requests (rules, context or a batch of them, method overrides, seed, deadline) with ranked "
    "grasps as JSON; one request at a time, --workers processes side by side, or --ray "
    "replicas across a cluster's machines. Message format: docs/service.md.",
    _arguments,
    epilog="examples: gracec serve --port 8642 --rules-dir rules --workers 2; "
    "gracec serve --ray 10.0.0.1:6379 --host 0.0.0.0 --workers 4",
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
    args.rules_dir = rules_dir(args.rules_dir)
    if args.autoscale < 1 or (args.autoscale > 1 and not args.ray):
        print("gracec serve: --autoscale MAX needs --ray and MAX >= 1", file=err)
        return EXIT_USAGE
    if args.ray:
        return _serve_on_ray(args, out, err)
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


def _serve_on_ray(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """`--ray`: deploy the replicas, print the serving line once they are ready, and take the
    deployment down (and a local Ray instance) on Ctrl-C or SIGTERM."""
    from gracelang.errors import BackendUnavailableError
    from gracelang.service import Limits, RequestError
    from gracelang.service.ray_serve import start

    replicas = args.workers or 1
    root = Path(args.rules_dir).resolve()
    if not root.is_dir():
        print(f"gracec serve: the rules folder {args.rules_dir} is not a folder", file=err)
        return EXIT_USAGE
    try:
        limits = Limits.parse(args.limits)
        deployed = start(
            args.ray, root, limits, replicas, args.host, args.port, autoscale=args.autoscale
        )
    except BackendUnavailableError as e:
        print(f"gracec serve: {e}", file=err)
        return EXIT_RUNTIME
    except (RequestError, OSError, ValueError, RuntimeError) as e:
        print(f"gracec serve: {e}", file=err)
        return EXIT_USAGE
    signal.signal(signal.SIGTERM, _interrupt)  # after ray.init, which sets its own handler
    where = "a local Ray instance" if args.ray == "local" else f"the Ray cluster at {args.ray}"
    grows = f" (each growing to {args.autoscale} under load)" if args.autoscale > 1 else ""
    print(
        f"serving {root} on {deployed.url} (POST /grasps, GET /health), {replicas} "
        f"replica{'s' if replicas > 1 else ''}{grows} on {where}",
        file=out,
    )
    out.flush()
    try:
        signal.pause()
    except KeyboardInterrupt:
        pass
    finally:
        deployed.close()
    return EXIT_OK
