"""The exception hierarchy: one root, one subclass per stage.

Every exception carries its facts as attributes (what was asked, what exists) so that callers can
render or test them without parsing messages.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gracelang.lang.diagnostics import Diagnostic


class GraceError(Exception):
    """Root of every error gracelang raises on purpose."""


class GraceSourceError(GraceError):
    """A `.grace` source has problems; `diagnostics` lists all of them (errors and warnings).

    `gracelang.lang.diagnostics.render_all(e.diagnostics, e.sources)` renders them with their
    source lines and carets.
    """

    def __init__(self, diagnostics: Sequence[Diagnostic], sources: dict[str, str] | None = None):
        self.diagnostics = tuple(diagnostics)
        self.sources = dict(sources or {})
        errors = [d for d in self.diagnostics if d.severity == "error"]
        first = errors[0].headline() if errors else "no errors"
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        super().__init__(first + more)


class GraceSyntaxError(GraceSourceError):
    """The source does not parse."""


class GraceSemanticError(GraceSourceError):
    """The source parses but breaks a rule of the language (names, units, priorities, ...)."""


class BackendError(GraceError):
    """A criterion backend failed or was used with inputs it cannot handle."""

    def __init__(self, backend: str, message: str):
        self.backend = backend
        super().__init__(f"{backend}: {message}")


class BackendUnavailableError(BackendError):
    """A backend is known but cannot run here (missing dependency or not implemented yet)."""

    def __init__(self, backend: str, reason: str, hint: str = ""):
        self.reason = reason
        self.hint = hint
        super().__init__(backend, reason + (f" ({hint})" if hint else ""))


def require_module(module: str, backend: str, install: str, reason: str = "") -> ModuleType:
    """`import module`, raising BackendUnavailableError(backend, `reason` (default: what is
    missing), `pip install <install>`) if it is missing, so that the message names the fix."""
    try:  # as an import statement does (a fromlist returns the submodule itself)
        return __import__(module, fromlist=["__name__"])
    except ImportError as e:
        raise BackendUnavailableError(
            backend, reason or f"{module} is missing: {e}", f"pip install {install}"
        ) from e


class UnknownBackendError(BackendError):
    """No backend is registered under that name."""

    def __init__(self, backend: str, available: Sequence[str], suggestion: str | None = None):
        self.available = tuple(available)
        self.suggestion = suggestion
        hint = f"did you mean '{suggestion}'? " if suggestion else ""
        super().__init__(
            backend, f"no such criterion backend; {hint}available: {', '.join(self.available)}"
        )


class ParameterError(GraceError):
    """A parameter value from outside a `.grace` source (a flag, a keyword, a request) is wrong."""

    def __init__(self, param: str, owner: str, message: str, hint: str = ""):
        self.param = param
        self.owner = owner
        self.message = message
        self.hint = hint
        super().__init__(message + (f"; {hint}" if hint else ""))


class GraceRuntimeError(GraceError):
    """Running a job failed for a reason outside the `.grace` source (scene, simulator, I/O)."""


class GraspFormatError(GraceError):
    """A grasp file is not what its format says (or a grasp set cannot be written in one).

    `path` is the file, `where` the key or line that is wrong (or None), `problem` what was found
    and `expected` what the format holds there, so that a user can fix the file from the message.
    """

    def __init__(
        self, path: object, problem: str, where: str | None = None, expected: str | None = None
    ):
        self.path = str(path)
        self.where = where
        self.problem = problem
        self.expected = expected
        place = self.path + (f": {where}" if where else "")
        super().__init__(f"{place}: {problem}" + (f"; expected {expected}" if expected else ""))
