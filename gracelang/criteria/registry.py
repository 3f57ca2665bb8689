"""The registry of criterion backends, by dotted name.

Built-in families are try-imported (qpsolvers style): a family whose dependency is missing is
recorded with the reason and an install hint instead of breaking the import of gracelang.
Third-party packages register through the `gracelang.criteria` entry-point group; an entry point
names a module or a `Criterion` subclass that calls `register` when imported.
"""

from __future__ import annotations

import difflib
import importlib
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points
from typing import TypeVar

from gracelang.criteria.base import Criterion
from gracelang.errors import BackendError, BackendUnavailableError, UnknownBackendError
from gracelang.lang.schema import BackendSchema

C = TypeVar("C", bound=type[Criterion])

ENTRY_POINT_GROUP = "gracelang.criteria"
BUILTIN_FAMILIES: dict[str, str] = {
    # family -> pip hint for its heaviest dependency
    "stability": "pip install torch==2.13.0",
    "execution": "pip install pin example-robot-data casadi",
    "collision": "pip install coal python-fcl",
    "intention": "pip install torch==2.13.0",
}


class Registry:
    """Names to criterion classes, plus the reasons why some families could not be loaded."""

    def __init__(self) -> None:
        self._classes: dict[str, type[Criterion]] = {}
        self._unavailable: dict[str, str] = {}  # family or plugin name -> reason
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
        """Import the built-in families and the entry points, once."""
        if self._loaded:
            return
        self._loaded = True
        for family, hint in BUILTIN_FAMILIES.items():
            try:
                importlib.import_module(f"gracelang.criteria.{family}")
            except ImportError as e:
                self._unavailable[family] = f"{e} ({hint})"
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            try:
                ep.load()
            except Exception as e:  # a broken plugin must not break gracelang
                self._unavailable[ep.name] = f"plugin {ep.value!r} failed to load: {e}"

    def names(self) -> Sequence[str]:
        self.load()
        return sorted(self._classes)

    def schema(self, name: str) -> BackendSchema | None:
        self.load()
        cls = self._classes.get(name)
        if cls is None:
            return None
        doc = (cls.__doc__ or "").strip().splitlines()
        return BackendSchema(name, cls.params, doc[0] if doc else "")

    def unavailable_reason(self, name: str) -> str | None:
        """Why `name` (or its family) could not be loaded, if that is why it is unknown."""
        self.load()
        return self._unavailable.get(name) or self._unavailable.get(name.split(".")[0])

    def unavailable(self) -> dict[str, str]:
        self.load()
        return dict(self._unavailable)

    def suggest(self, name: str) -> str | None:
        matches = difflib.get_close_matches(name, self.names(), n=1, cutoff=0.6)
        return matches[0] if matches else None

    def get(self, name: str) -> type[Criterion]:
        """The class registered as `name`, or an error that lists what exists."""
        self.load()
        if name in self._classes:
            return self._classes[name]
        reason = self.unavailable_reason(name)
        if reason:
            raise BackendUnavailableError(name, reason)
        raise UnknownBackendError(name, self.names(), self.suggest(name))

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
