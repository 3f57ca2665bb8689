"""gracelang: ranked grasp criteria as a checked language, compiled to a differentiable utility.

The names below are the whole public API. They are imported on first use (PEP 562), so that
`import gracelang` and the commands that only read text (`gracec check`, `fmt`, `explain`, the
language server) start without torch or any backend library.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

__version__ = "0.1.0"

_SOURCES = {
    "Analysis": "gracelang.compiler",
    "analyze_file": "gracelang.compiler",
    "analyze_source": "gracelang.compiler",
    "compile_file": "gracelang.compiler",
    "compile_source": "gracelang.compiler",
    "Evaluation": "gracelang.compiler.evaluation",
    "Hierarchy": "gracelang.compiler.hierarchy",
    "Context": "gracelang.context",
    "ObjectCloud": "gracelang.context",
    "REGISTRY": "gracelang.criteria",
    "Criterion": "gracelang.criteria",
    "register": "gracelang.criteria",
    "BackendError": "gracelang.errors",
    "BackendUnavailableError": "gracelang.errors",
    "GraceError": "gracelang.errors",
    "GraceRuntimeError": "gracelang.errors",
    "GraceSemanticError": "gracelang.errors",
    "GraceSourceError": "gracelang.errors",
    "GraceSyntaxError": "gracelang.errors",
    "ParameterError": "gracelang.errors",
    "GraspFormatError": "gracelang.errors",
    "UnknownBackendError": "gracelang.errors",
    "OptimizationResult": "gracelang.optim",
    "optimize": "gracelang.optim",
    "GraspSet": "gracelang.io",
    "read_grasps": "gracelang.io",
    "write_grasps": "gracelang.io",
}

__all__ = [
    "REGISTRY",
    "Analysis",
    "BackendError",
    "BackendUnavailableError",
    "Context",
    "Criterion",
    "Evaluation",
    "GraceError",
    "GraceRuntimeError",
    "GraceSemanticError",
    "GraceSourceError",
    "GraceSyntaxError",
    "GraspFormatError",
    "GraspSet",
    "Hierarchy",
    "ObjectCloud",
    "OptimizationResult",
    "ParameterError",
    "UnknownBackendError",
    "__version__",
    "analyze_file",
    "analyze_source",
    "compile_file",
    "compile_source",
    "optimize",
    "read_grasps",
    "register",
    "write_grasps",
]

if TYPE_CHECKING:
    from gracelang.compiler import (
        Analysis,
        analyze_file,
        analyze_source,
        compile_file,
        compile_source,
    )
    from gracelang.compiler.evaluation import Evaluation
    from gracelang.compiler.hierarchy import Hierarchy
    from gracelang.context import Context, ObjectCloud
    from gracelang.criteria import REGISTRY, Criterion, register
    from gracelang.errors import (
        BackendError,
        BackendUnavailableError,
        GraceError,
        GraceRuntimeError,
        GraceSemanticError,
        GraceSourceError,
        GraceSyntaxError,
        GraspFormatError,
        ParameterError,
        UnknownBackendError,
    )
    from gracelang.io import GraspSet, read_grasps, write_grasps
    from gracelang.optim import OptimizationResult, optimize

__getattr__ = lazy_exports(__name__, _SOURCES, globals())
