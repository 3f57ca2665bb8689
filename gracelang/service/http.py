"""`gracec serve`'s transport: the warm GraspService (service/grasps.py) over HTTP + JSON, with
the standard library's http.server; `POST /grasps` and `GET /health`. Format: docs/service.md.

One request at a time: the server is single-threaded, and up to `QUEUE` further connections
wait in the listening socket's backlog (the kernel refuses the rest). Every connection gets
`READ_TIMEOUT` seconds to deliver its request, so a client that stalls or disconnects
mid-request costs at most that long and the next one is served.
"""

from __future__ import annotations

import json
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, HTTPServer
from typing import Any

from gracelang.errors import GraceError, GraceSourceError, ParameterError
from gracelang.service.grasps import GraspService
from gracelang.service.requests import RequestError

MAX_BODY = 32 * 1024 * 1024  # [bytes] a 100,000-point cloud as JSON is about 7 MB
QUEUE = 8  # connections waiting while one request is served
READ_TIMEOUT = 10.0  # [s] for a client to send its whole request


def error_body(kind: str, error: BaseException) -> dict[str, Any]:
    """{"ok": false, "error": {...}}: the kind, the message and, for .grace sources, the
    diagnostics as text (they quote only the request's text and files under the folder)."""
    from gracelang.compiler.frontend import render_error

    out: dict[str, Any] = {"kind": kind, "message": str(error)}
    if isinstance(error, GraceSourceError):
        out["diagnostics"] = render_error(error)
    return {"ok": False, "error": out}


def _classify(error: Exception) -> tuple[HTTPStatus, str]:
    if isinstance(error, RequestError):
        return HTTPStatus.BAD_REQUEST, "bad-request"
    if isinstance(error, GraceSourceError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "diagnostics"
    if isinstance(error, ParameterError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "bad-overrides"
    if isinstance(error, GraceError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "grace-error"
    return HTTPStatus.INTERNAL_SERVER_ERROR, "internal"


class _Handler(BaseHTTPRequestHandler):
    service: GraspService  # set on the subclass `make_server` builds
    timeout = READ_TIMEOUT
    server_version = "gracelang-serve"

    def do_GET(self) -> None:
        if self.path != "/health":
            return self._send(HTTPStatus.NOT_FOUND, _bad("not-found", "GET /health only"))
        self._send(HTTPStatus.OK, {"ok": True, **self._state()})

    def do_POST(self) -> None:
        if self.path != "/grasps":
            return self._send(HTTPStatus.NOT_FOUND, _bad("not-found", "POST /grasps only"))
        length = self.headers.get("Content-Length")
        if length is None or not length.isdigit():
            return self._send(HTTPStatus.LENGTH_REQUIRED, _bad("bad-request", "Content-Length?"))
        if int(length) > MAX_BODY:
            message = f"the body has {length} bytes; the limit is {MAX_BODY}"
            return self._send(HTTPStatus.REQUEST_ENTITY_TOO_LARGE, _bad("too-large", message))
        data = self.rfile.read(int(length))
        if len(data) < int(length):
            self.close_connection = True  # the client went away mid-request: nobody to answer
            return None
        try:
            body = json.loads(data)
        except (UnicodeDecodeError, json.JSONDecodeError) as e:
            return self._send(HTTPStatus.BAD_REQUEST, _bad("bad-json", f"not JSON: {e}"))
        try:
            response = self.service.answer(body)
        except Exception as e:  # the service keeps serving whatever one request does
            status, kind = _classify(e)
            try:
                body = error_body(kind, e)
            except Exception:  # never leave a client without an answer
                body = _bad(kind, str(e))
            return self._send(status, body)
        self._send(HTTPStatus.OK, response)

    def _state(self) -> dict[str, Any]:
        return {
            "rules_dir": str(self.service.root),
            "hierarchies": len(self.service.hierarchies),
            "contexts": len(self.service.contexts),
        }

    def _send(self, status: HTTPStatus, body: dict[str, Any]) -> None:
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


def _bad(kind: str, message: str) -> dict[str, Any]:
    return {"ok": False, "error": {"kind": kind, "message": message}}


class ServiceServer(HTTPServer):
    """The HTTP server of `gracec serve`; `verbose` logs each request on stderr."""

    request_queue_size = QUEUE
    verbose = False

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A connection that broke (timeout, reset) is dropped quietly; serving goes on."""


def make_server(service: GraspService, host: str = "127.0.0.1", port: int = 8642) -> ServiceServer:
    """An HTTP server for `service` bound to host:port (port 0: any free one)."""
    handler = type("Handler", (_Handler,), {"service": service})
    return ServiceServer((host, port), handler)
