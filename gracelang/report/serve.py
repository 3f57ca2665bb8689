"""Serve a run folder's report.html on the loopback address, for `gracec view`.

The page needs no server (it opens from file://), but a URL is what a remote shell, a
container or a notebook can forward. The server is bounded: it listens on 127.0.0.1 only,
answers GET/HEAD for the files of that one folder (no listings, nothing outside it), one
request at a time with a socket timeout, and stops on Ctrl-C.
"""

from __future__ import annotations

import os
import sys
import webbrowser
from functools import partial
from http.server import HTTPServer, SimpleHTTPRequestHandler
from pathlib import Path
from typing import TextIO

from gracelang.report.data import ReportError

HOST = "127.0.0.1"
REQUEST_TIMEOUT = 10.0  # [s] a client that stalls longer is dropped
PAGE = "report.html"


def find_report(path: str | Path) -> Path:
    """The report.html of a run folder (or the .html file given)."""
    path = Path(path)
    page = path if path.suffix == ".html" else path / PAGE
    if not page.is_file():
        where = "file" if path.suffix == ".html" else f"run folder (no {PAGE} in it)"
        raise ReportError(f"{path}: not a report {where}; runs write one beside report.json")
    return page


class _FolderHandler(SimpleHTTPRequestHandler):
    """The folder's files only: no directory listings, no request log on stderr."""

    timeout = REQUEST_TIMEOUT

    def list_directory(self, path: str | os.PathLike[str]) -> None:
        self.send_error(404, "no listings")

    def log_message(self, format: str, *args: object) -> None:
        pass


class ReportServer(HTTPServer):
    """An HTTP server on 127.0.0.1 for the folder holding `page`; port 0 picks a free one."""

    def __init__(self, page: Path, port: int = 0) -> None:
        self.page = page
        handler = partial(_FolderHandler, directory=str(page.parent.resolve()))
        super().__init__((HOST, port), handler)

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.server_port}/{self.page.name}"


def has_display() -> bool:
    """Whether a browser window can open here (macOS and Windows: yes; else X11/Wayland)."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def serve(path: str | Path, port: int = 0, browser: bool = True, out: TextIO | None = None) -> None:
    """Serve the report until Ctrl-C; open it in a browser when there is a display."""
    out = out or sys.stdout
    server = ReportServer(find_report(path), port)
    try:
        print(f"serving {server.page} at {server.url} (Ctrl-C to stop)", file=out, flush=True)
        if browser and has_display() and not webbrowser.open(server.url):
            print("no browser found: open the URL above", file=out, flush=True)
        server.serve_forever()
    except KeyboardInterrupt:
        print("stopped", file=out)
    finally:
        server.server_close()
