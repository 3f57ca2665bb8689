"""The registry of criterion backends, by dotted name.

Built-in backends are data first (`catalog.py`): their schemas answer the checker, `gracec
backends` and the language server without importing torch or any backend library, and a
built-in's module is imported only when a criterion is created. A family whose dependency is
missing is recorded with the reason and an install hint (qpsolvers style) instead of breaking
gracelang. Third-party packages register through the `gracelang.criteria` entry-point group;
an entry point names a module or a `Criterion` subclass that calls `register` when imported.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import BUILTINS, Builtin
from gracelang.errors import BackendError, BackendUnavailableError, UnknownBackendError
from gracelang.schema.params import BackendSchema

C = TypeVar("C", bound=type[Criterion])

ENTRY_POINT_GROUP = "gracelang.criteria"
INSTALL_HINTS: dict[str, str] = {
    # importable module -> the pip command that provides it
    "torch": "pip install torch==2.13.0",
    "pinocchio": "pip install pin",
    "numba": "pip install numba",
    "coal": "pip install coal",
}


def entry_points(group: str) -> Sequence[Any]:
    """The installed plugins of `group`; importlib.metadata costs 30-50 ms, so only on demand."""
    from importlib.metadata import entry_points as installed

    return list(installed(group=group))


class Registry:
    """Names to criterion classes, plus the reasons why some backends could not be loaded.

    `builtins` are the catalog's data; a test registry passes `{}` to have none.
    """

    def __init__(self, builtins: dict[str, Builtin] | None = None) -> None:
        self._builtins = dict(BUILTINS if builtins is None else builtins)
        self._classes: dict[str, type[Criterion]] = {}
        self._unavailable: dict[str, str] = {}  # builtin, family or plugin name -> reason
        self._loaded = False

    def register(self, name: str) -> Callable[[C], C]:
        """Class decorator: `@register("collision.boxes")`."""

        def decorate(cls: C) -> C:
            if "." not in name:
                raise ValueError(f"criterion name {name!r} must be dotted: family.name")
            existing = self._classes.get(name)
            if existing is not None and existing is not cls:
                raise ValueError(f"criterion {name!r} already registered by {existing!r}")
            cls.name = name
            self._classes[name] = cls
            return cls

        return decorate

    def load(self) -> None:
        """Import the entry points (third-party backends), once; built-ins stay data."""
        if self._loaded:
            return
        self._loaded = True
        for ep in entry_points(ENTRY_POINT_GROUP):
            try:
                ep.load()
            except Exception as e:  # a broken plugin must not break gracelang
                self._unavailable[ep.name] = f"plugin {ep.value!r} failed to load: {e}"

    def names(self) -> Sequence[str]:
        self.load()
        return sorted(set(self._builtins) | set(self._classes))

    def schema(self, name: str) -> BackendSchema | None:
        if name in self._builtins:
            return self._builtins[name].schema
        self.load()
        cls = self._classes.get(name)
        if cls is None:
            return None
        doc = (cls.__doc__ or "").strip().splitlines()
        return BackendSchema(name, cls.params, doc[0] if doc else "")

    def unavailable_reason(self, name: str) -> str | None:
        """Why `name` cannot run here (a missing library, a broken plugin), else None.

        For a built-in this asks only whether its libraries can be found, without importing them.
        """
        builtin = self._builtins.get(name)
        if builtin is not None:
            missing = [m for m in builtin.requires if importlib.util.find_spec(m) is None]
            if missing:
                hints = "; ".join(INSTALL_HINTS.get(m, f"pip install {m}") for m in missing)
                return f"needs {', '.join(missing)} ({hints})"
            return self._unavailable.get(name)
        self.load()
        return self._unavailable.get(name) or self._unavailable.get(name.split(".")[0])

    def unavailable(self) -> dict[str, str]:
        """Every backend or plugin that cannot run here, with the reason."""
        self.load()
        reasons = {name: self.unavailable_reason(name) for name in self._builtins}
        found = {name: reason for name, reason in reasons.items() if reason}
        return {**found, **self._unavailable}

    def suggest(self, name: str) -> str | None:
        matches = difflib.get_close_matches(name, self.names(), n=1, cutoff=0.6)
        return matches[0] if matches else None

    def get(self, name: str) -> type[Criterion]:
        """The class registered as `name`, or an error that lists what exists."""
        if name in self._builtins and name not in self._classes:
            reason = self.unavailable_reason(name)
            if reason:
                raise BackendUnavailableError(name, reason)
            self._import_builtin(name)
        self.load()
        if name in self._classes:
            return self._classes[name]
        reason = self.unavailable_reason(name)
        if reason:
            raise BackendUnavailableError(name, reason)
        raise UnknownBackendError(name, self.names(), self.suggest(name))

    def _import_builtin(self, name: str) -> None:
        """Import the module of a built-in; it registers with the global registry, whose class
        this registry then takes (a registry of its own shares the built-in classes)."""
        builtin = self._builtins[name]
        try:
            importlib.import_module(builtin.module)
        except ImportError as e:
            self._unavailable[name] = f"{e} ({self._hint(builtin)})"
            return
        cls = REGISTRY._classes.get(name)
        if cls is not None:
            self._classes[name] = cls

    @staticmethod
    def _hint(builtin: Builtin) -> str:
        return "; ".join(INSTALL_HINTS.get(m, f"pip install {m}") for m in builtin.requires)

    def create(self, name: str, **values: object) -> Criterion:
        cls = self.get(name)
        try:
            return cls(**values)
        except BackendError:
            raise
        except Exception as e:
            raise BackendError(name, f"could not be created: {e}") from e


REGISTRY = Registry()
register = REGISTRY.register
