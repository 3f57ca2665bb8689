"""compiler stage: checked AST → Hierarchy, and the utility maths (docs/language.md)."""

from gracelang.compiler.frontend import (
    Analysis,
    analyze_file,
    analyze_source,
    compile_file,
    compile_source,
)
from gracelang.compiler.ir import (
    CriterionNode,
    EmptySpecialization,
    HierarchySpec,
    Level,
    OptimizeSpec,
    SpecializationNeeded,
)
from gracelang.compiler.lower import optimizer_defaults
from gracelang.lang.conditions import Situation

__all__ = [
    "Analysis",
    "CriterionNode",
    "EmptySpecialization",
    "HierarchySpec",
    "Level",
    "OptimizeSpec",
    "Situation",
    "SpecializationNeeded",
    "analyze_file",
    "analyze_source",
    "compile_file",
    "compile_source",
    "optimizer_defaults",
]
