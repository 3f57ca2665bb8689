"""gracelang: ranked grasp criteria as a checked language, compiled to a differentiable utility."""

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
    UnknownBackendError,
)
from gracelang.optim import OptimizationResult, optimize

__version__ = "0.1.0"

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
    "Hierarchy",
    "ObjectCloud",
    "OptimizationResult",
    "UnknownBackendError",
    "__version__",
    "analyze_file",
    "analyze_source",
    "compile_file",
    "compile_source",
    "optimize",
    "register",
]
