"""compiler stage: checked AST → Hierarchy, and the utility maths (DESIGN.md §1, §2)."""

from gracelang.compiler.frontend import (
    Analysis,
    analyze_file,
    analyze_source,
    compile_file,
    compile_source,
)
from gracelang.compiler.ir import CriterionNode, HierarchySpec, Level, OptimizeSpec
from gracelang.compiler.lower import optimizer_defaults

__all__ = [
    "Analysis",
    "CriterionNode",
    "HierarchySpec",
    "Level",
    "OptimizeSpec",
    "analyze_file",
    "analyze_source",
    "compile_file",
    "compile_source",
    "optimizer_defaults",
]
