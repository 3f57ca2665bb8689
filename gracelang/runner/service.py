"""`gracec serve`: a warm grasp service over HTTP + JSON (the standard library's http.server).

A robot that asks for grasps again and again should not pay the imports, the backends' loading
(kernels, the stability network) and the perception of its scene on every call. The service
keeps compiled hierarchies (by the hash of their rules text), perceived scenes and clouds
(with the criteria's per-context caches: sphere trees, grouped part points, IK warm starts) in
small LRU caches, and answers `POST /grasps` with the ranked grasps, their probabilities and
levels as `gracelang.optimize` returns them. Format: docs/service.md.

One request at a time: the server is single-threaded, and up to `QUEUE` further connections
wait in the listening socket's backlog (the kernel refuses the rest). Every connection gets
`READ_TIMEOUT` seconds to deliver its request, so a client that stalls or disconnects
mid-request costs at most that long and the next one is served.
"""

from __future__ import annotations

import json
import time
from collections import OrderedDict
from collections.abc import Callable
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, HTTPServer
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.errors import GraceError, GraceSourceError, ParameterError
from gracelang.runner.service_requests import (
    CloudSpec,
    GraspRequest,
    RequestError,
    SceneSpec,
    parse_request,
)

if TYPE_CHECKING:
    from gracelang.compiler.hierarchy import Hierarchy
    from gracelang.context import Context

MAX_BODY = 32 * 1024 * 1024  # [bytes] a 100,000-point cloud as JSON is about 7 MB
QUEUE = 8  # connections waiting while one request is served
READ_TIMEOUT = 10.0  # [s] for a client to send its whole request
CACHED_HIERARCHIES = 16
CACHED_CONTEXTS = 4  # a perceived scene with its criteria caches is ~10-50 MB


class _LRU(OrderedDict):
    def __init__(self, size: int) -> None:
        super().__init__()
        self.size = size

    def get_or_make(self, key: Any, make: Callable[[], Any]) -> tuple[Any, bool]:
        """The cached value (and True), or a new one made now (and False)."""
        if key in self:
            self.move_to_end(key)
            return self[key], True
        value = make()
        self[key] = value
        while len(self) > self.size:
            self.popitem(last=False)
        return value, False


class GraspService:
    """The warm state and the answer to one checked request (no transport here)."""

    def __init__(self, rules_dir: str | Path) -> None:
        self.root = Path(rules_dir).resolve()
        if not self.root.is_dir():
            raise RequestError(f"the rules folder {rules_dir} is not a folder")
        self.hierarchies = _LRU(CACHED_HIERARCHIES)
        self.contexts = _LRU(CACHED_CONTEXTS)

    def answer(self, body: Any) -> dict[str, Any]:
        """The response for a decoded JSON body; raises GraceError subclasses on bad input."""
        from gracelang.optim import optimize

        start = time.perf_counter()
        request = parse_request(body, self.root)
        hierarchy, warm_rules = self.hierarchies.get_or_make(
            request.rules.key, lambda: self._compile(request)
        )
        method, overrides = self._overrides(hierarchy, request)
        context, warm_context = self.contexts.get_or_make(
            request.context.key if isinstance(request.context, CloudSpec) else request.context,
            lambda: self._context(request.context),
        )
        result = optimize(hierarchy, context, method, **overrides)
        return {
            "ok": True,
            "hierarchy": hierarchy.name,
            "spec_hash": hierarchy.spec_hash,
            "method": result.method,
            "params": dict(result.params),
            "criteria": list(result.evaluation.criteria),
            "grasps": result.grasps.detach().numpy().tolist(),
            "utility": result.utility.tolist(),
            "level_satisfied": result.level_satisfied.tolist(),
            "level_probabilities": result.evaluation.level_probabilities.detach().tolist(),
            "probabilities": {k: v.tolist() for k, v in result.probabilities.items()},
            "cached": {"rules": warm_rules, "context": warm_context},
            "timings": {**result.timings, "request": time.perf_counter() - start},
        }

    def _compile(self, request: GraspRequest) -> Hierarchy:
        from gracelang.compiler import compile_source

        rules = request.rules
        return compile_source(rules.text, rules.shown, rules.base_dir)

    def _overrides(self, hierarchy: Hierarchy, request: GraspRequest) -> tuple[str, dict[str, Any]]:
        """The method and the request's overrides, checked as the command line's flags are
        (`resolve_params`: `check_values` against the method's schema)."""
        from gracelang.optim import resolve_params

        method, _ = resolve_params(hierarchy, request.method, request.overrides)
        return method, request.overrides

    def _context(self, spec: CloudSpec | SceneSpec) -> Context:
        from gracelang.context import Context

        if isinstance(spec, CloudSpec):
            mask = spec.target_mask
            labels = None if spec.part_labels is None else spec.part_labels[mask]
            return Context.from_arrays(
                spec.points[mask],
                object_normals=None if spec.normals is None else spec.normals[mask],
                part_labels=labels,
                part_names=spec.part_names,
                object_kind=spec.object_kind,
                environment_points=spec.points[~mask],
                T_world_base=spec.T_world_base,
                task=spec.task,
            )
        from gracelang import sim

        with sim.build_world(spec.scene) as world:
            target = spec.target or world.scene.target
            if target not in world.objects:
                raise RequestError(f"scene {world.scene.name!r} has no object {target!r}")
            return sim.perceive(world, target=target).context(target)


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
