"""One request's reply, status and JSON body, whoever serves it: the in-process server or a
worker process (`workers.py`). Every failure becomes `{"ok": false, "error": {...}}` with the
kind and status of docs/service.md's table; nothing a request does stops the service."""

from __future__ import annotations

import json
import time
from http import HTTPStatus
from typing import Any

from gracelang.errors import GraceError, GraceSourceError, ParameterError
from gracelang.service.grasps import GraspService
from gracelang.service.requests import LimitError, RequestError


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
