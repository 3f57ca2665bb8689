"""One request's reply, status and JSON body, whoever serves it: the in-process server, a
worker process (`workers.py`) or a Ray Serve replica (`ray_serve.py`). Every failure becomes
`{"ok": false, "error": {...}}` with the kind and status of docs/service.md's table; nothing a
request does stops the service. The checks a front makes before reading a body
(`refuse_post`) and the state `GET /health` reports (`health`) are here too, so that every
front answers alike."""

from __future__ import annotations

import json
import time
from http import HTTPStatus
from typing import Any

from gracelang.errors import GraceError, GraceSourceError, ParameterError
from gracelang.service.grasps import GraspService
from gracelang.service.requests import LimitError, RequestError

MAX_BODY = 32 * 1024 * 1024  # [bytes] a 100,000-point cloud as JSON is about 7 MB


def refuse_post(path: str, length: str | None) -> tuple[int, dict[str, Any]] | None:
    """The reply to a POST to `path` with header Content-Length `length` that is refused
    before its body is read (not /grasps, no length, over `MAX_BODY`); None to read it."""
    if path != "/grasps":
        return HTTPStatus.NOT_FOUND, bad("not-found", "POST /grasps only")
    if length is None or not length.isdigit():
        return HTTPStatus.LENGTH_REQUIRED, bad("bad-request", "Content-Length?")
    if int(length) > MAX_BODY:
        message = f"the body has {length} bytes; the limit is {MAX_BODY}"
        return HTTPStatus.REQUEST_ENTITY_TOO_LARGE, bad("too-large", message)
    return None


def health(service: GraspService) -> dict[str, Any]:
    """`GET /health`'s body for one warm service: its folder, cache sizes and caps."""
    return {
        "ok": True,
        "rules_dir": str(service.root),
        "hierarchies": len(service.hierarchies),
        "contexts": len(service.contexts),
        "limits": service.limits.as_dict(),
    }


def respond(service: GraspService, data: bytes, arrived: float) -> tuple[int, dict[str, Any]]:
    """The status and body for the request body `data`, which arrived at `arrived` (a
    `time.time()` reading, so that a request's deadline counts from its arrival in any
    process)."""
    started = time.perf_counter() - max(0.0, time.time() - arrived)
    try:
        body = json.loads(data)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        return HTTPStatus.BAD_REQUEST, bad("bad-json", f"not JSON: {e}")
    try:
        return HTTPStatus.OK, service.answer(body, started)
    except Exception as e:  # the service keeps serving whatever one request does
        status, kind = classify(e)
        try:
            return status, error_body(kind, e)
        except Exception:  # never leave a client without an answer
            return status, bad(kind, str(e))


def error_body(kind: str, error: BaseException) -> dict[str, Any]:
    """{"ok": false, "error": {...}}: the kind, the message and, for .grace sources, the
    diagnostics as text (they quote only the request's text and files under the folder)."""
    from gracelang.compiler.frontend import render_error

    out: dict[str, Any] = {"kind": kind, "message": str(error)}
    if isinstance(error, GraceSourceError):
        out["diagnostics"] = render_error(error)
    return {"ok": False, "error": out}


def classify(error: Exception) -> tuple[HTTPStatus, str]:
    """The status and kind of a failed request (docs/service.md, Errors)."""
    from gracelang.optim.deadline import DeadlineError

    if isinstance(error, LimitError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "over-limit"
    if isinstance(error, DeadlineError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "deadline"
    if isinstance(error, RequestError):
        return HTTPStatus.BAD_REQUEST, "bad-request"
    if isinstance(error, GraceSourceError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "diagnostics"
    if isinstance(error, ParameterError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "bad-overrides"
    if isinstance(error, GraceError):
        return HTTPStatus.UNPROCESSABLE_ENTITY, "grace-error"
    return HTTPStatus.INTERNAL_SERVER_ERROR, "internal"


def bad(kind: str, message: str) -> dict[str, Any]:
    return {"ok": False, "error": {"kind": kind, "message": message}}
