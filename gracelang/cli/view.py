"""`gracec view RUN_FOLDER`: serve a run's report.html on 127.0.0.1 and open it."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, EXIT_USAGE, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("folder", metavar="RUN_FOLDER", help="a run folder, or a report .html")
    parser.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (default: free)")
    parser.add_argument(
        "--no-browser", action="store_true", help="only print the URL, open no browser"
    )


@command(
    "view",
    "serve a run's interactive 3D report",
    "Serve RUN_FOLDER/report.html (the scene cloud and the grasps in 3D, with each grasp's "
    "criteria, level and outcome) on 127.0.0.1 until Ctrl-C, and open it in a browser when "
    "there is a display. The page also opens straight from the file, with no server.",
    _arguments,
    epilog="example: gracec view runs/20260101-120000-handover-shelf --port 8765 --no-browser",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Serve the report until interrupted; a folder without one is a usage error."""
    from gracelang.report import ReportError
    from gracelang.report.serve import serve

    if not 0 <= args.port <= 65535:
        print(f"gracec view: error: --port must be in 0..65535, got {args.port}", file=err)
        return EXIT_USAGE
    try:
        serve(args.folder, args.port, browser=not args.no_browser, out=out)
    except ReportError as e:
        print(f"gracec view: error: {e}", file=err)
        return EXIT_USAGE
    except OSError as e:  # the port is taken, or not ours to bind
        print(f"gracec view: error: cannot serve on 127.0.0.1:{args.port}: {e}", file=err)
        return EXIT_USAGE
    return EXIT_OK
