"""`gracec serve`'s transport: HTTP + JSON with the standard library's http.server;
`POST /grasps` and `GET /health`. Format: docs/service.md.

In-process (`make_server`): one request at a time, the server single-threaded, and up to
`QUEUE` further connections waiting in the listening socket's backlog (the kernel refuses the
rest). With worker processes (`make_pool_server`): one thread per connection, each handing its
request to the `WorkerPool` and waiting for the answer. Either way every connection gets
`READ_TIMEOUT` seconds to deliver its request, so a client that stalls or disconnects
mid-request costs at most that long and is never answered twice.
"""

from __future__ import annotations

import json
import time
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, HTTPServer, ThreadingHTTPServer
from typing import Any

from gracelang.service.grasps import GraspService
from gracelang.service.replies import bad, health, refuse_post, respond
from gracelang.service.workers import WorkerPool, context_key

QUEUE = 8  # connections waiting while one request is served (in-process)
READ_TIMEOUT = 10.0  # [s] for a client to send its whole request


class _Handler(BaseHTTPRequestHandler):
    timeout = READ_TIMEOUT
    server_version = "gracelang-serve"

    def do_GET(self) -> None:
        if self.path != "/health":
            return self._send(HTTPStatus.NOT_FOUND, bad("not-found", "GET /health only"))
        self._send(HTTPStatus.OK, self._state())

    def do_POST(self) -> None:
        length = self.headers.get("Content-Length")
        refused = refuse_post(self.path, length)
        if refused is not None:
            return self._send(*refused)
        assert length is not None
        data = self.rfile.read(int(length))
        if len(data) < int(length):
            self.close_connection = True  # the client went away mid-request: nobody to answer
            return None
        status, body = self._answer(data, time.time())
        self._send(status, body)

    def _answer(self, data: bytes, arrived: float) -> tuple[int, dict[str, Any]]:
        raise NotImplementedError

    def _state(self) -> dict[str, Any]:
        raise NotImplementedError

    def _send(self, status: int, body: dict[str, Any]) -> None:
        data = json.dumps(body).encode()
        try:
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)
        except OSError:  # the client is gone; the next one is served
            self.close_connection = True

    def log_message(self, format: str, *args: Any) -> None:
        if getattr(self.server, "verbose", False):
            super().log_message(format, *args)


class _InProcess(_Handler):
    service: GraspService  # set on the subclass `make_server` builds

    def _answer(self, data: bytes, arrived: float) -> tuple[int, dict[str, Any]]:
        return respond(self.service, data, arrived)

    def _state(self) -> dict[str, Any]:
        return health(self.service)


class _Pooled(_Handler):
    pool: WorkerPool  # set on the subclass `make_pool_server` builds

    def _answer(self, data: bytes, arrived: float) -> tuple[int, dict[str, Any]]:
        try:
            key = context_key(json.loads(data))
        except (UnicodeDecodeError, json.JSONDecodeError):
            key = ""  # the worker answers it with `bad-json`
        return self.pool.answer(data, arrived, key)

    def _state(self) -> dict[str, Any]:
        return {
            "ok": True,
            "rules_dir": self.pool.rules_dir,
            "workers": self.pool.health(),
            "limits": self.pool.limits.as_dict(),
        }


class ServiceServer(HTTPServer):
    """The in-process HTTP server of `gracec serve`; `verbose` logs each request on stderr."""

    request_queue_size = QUEUE
    verbose = False

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A connection that broke (timeout, reset) is dropped quietly; serving goes on."""


class PoolServer(ThreadingHTTPServer):
    """The HTTP front of `gracec serve --workers N`: a thread per connection."""

    daemon_threads = True
    request_queue_size = 64
    verbose = False

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A connection that broke (timeout, reset) is dropped quietly; serving goes on."""


def make_server(service: GraspService, host: str = "127.0.0.1", port: int = 8642) -> ServiceServer:
    """An HTTP server for `service` bound to host:port (port 0: any free one)."""
    handler = type("Handler", (_InProcess,), {"service": service})
    return ServiceServer((host, port), handler)


def make_pool_server(pool: WorkerPool, host: str = "127.0.0.1", port: int = 8642) -> PoolServer:
    """An HTTP server for the worker `pool` bound to host:port (port 0: any free one)."""
    handler = type("Handler", (_Pooled,), {"pool": pool})
    return PoolServer((host, port), handler)
