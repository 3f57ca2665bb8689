"""Exports of a package imported on first use (PEP 562).

The packages whose names pull in torch (`gracelang`, `geometry`, `experiments`) export through
this, so that importing one light name from them does not load the numerical stack.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any


def lazy_exports(
    package: str, sources: dict[str, str], namespace: dict[str, Any]
) -> Callable[[str], Any]:
    """A module `__getattr__` serving `sources` (name -> module; a module named by itself when
    name is its last part) and caching each value in the package's `namespace`."""

    def getattr_(name: str) -> Any:
        if name not in sources:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(sources[name])
        value = module if sources[name].rsplit(".", 1)[-1] == name else getattr(module, name)
        namespace[name] = value
        return value

    return getattr_
