"""Import a backend's library, or say which backend needs it and how to install it."""

from __future__ import annotations

import importlib
from types import ModuleType

from gracelang.errors import BackendUnavailableError


def require_module(module: str, backend: str, install: str) -> ModuleType:
    """`import module`, raising BackendUnavailableError(backend, ..., `pip install <install>`)
    if it is missing, so that `gracec backends` and the run report name the fix."""
    try:
        return importlib.import_module(module)
    except ImportError as e:
        raise BackendUnavailableError(
            backend, f"{module} is missing: {e}", f"pip install {install}"
        ) from e
