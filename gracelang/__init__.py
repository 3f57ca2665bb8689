"""gracelang: ranked grasp criteria as a checked language, compiled to a differentiable utility."""

from gracelang.context import Context, ObjectCloud
from gracelang.errors import (
    BackendError,
    BackendUnavailableError,
    GraceError,
    GraceRuntimeError,
    GraceSemanticError,
    GraceSourceError,
    GraceSyntaxError,
    UnknownBackendError,
)

__version__ = "0.1.0"

__all__ = [
    "BackendError",
    "BackendUnavailableError",
    "Context",
    "GraceError",
    "GraceRuntimeError",
    "GraceSemanticError",
    "GraceSourceError",
    "GraceSyntaxError",
    "ObjectCloud",
    "UnknownBackendError",
    "__version__",
]
