"""Lowering: the checked program becomes a `HierarchySpec` (levels of criterion nodes)."""

from __future__ import annotations

from pathlib import Path

from gracelang.compiler.ir import CriterionNode, HierarchySpec, Level, OptimizeSpec
from gracelang.lang import ast
from gracelang.lang.checks import CheckState
from gracelang.schema.methods import DEFAULT_METHOD, METHOD_LOOKUP
from gracelang.schema.params import ParamValue, SchemaLookup


def default_name(path: str) -> str:
    stem = Path(path).stem
    return stem if path != "<string>" and stem.isidentifier() else "main"


def lower(state: CheckState) -> HierarchySpec:
    """Build the spec; only called when the checks found no errors."""
    headers = state.items(ast.HierarchyDecl)
    name = headers[0].name.text if headers else default_name(state.path)
    levels = tuple(_level(state, state.levels[index]) for index in sorted(state.levels))
    warnings = tuple(d for d in state.sink.sorted() if d.severity == "warning")
    return HierarchySpec(name, levels, _optimize(state), state.path, warnings)


def _level(state: CheckState, decl: ast.PriorityDecl) -> Level:
    nodes = []
    for ref in decl.names:
        declared = state.criteria[ref.text]
        resolved = state.arguments[ref.text]
        nodes.append(
            CriterionNode(
                ref.text,
                declared.decl.backend.text,
                resolved.values,
                resolved.explicit,
                declared.path,
                declared.decl.span,
            )
        )
    return Level(decl.level, tuple(nodes))


def optimizer_defaults(
    method: str, optimizers: SchemaLookup = METHOD_LOOKUP
) -> dict[str, ParamValue]:
    """What `optimize METHOD` without arguments means: each parameter's default."""
    schema = optimizers.schema(method)
    params = schema.params if schema is not None else ()
    return {p.name: p.default for p in params if p.default is not None}


def _optimize(state: CheckState) -> OptimizeSpec:
    if state.optimize is None:
        defaults = optimizer_defaults(DEFAULT_METHOD, state.optimizers)
        return OptimizeSpec(DEFAULT_METHOD, defaults, frozenset())
    decl, resolved = state.optimize
    return OptimizeSpec(decl.method.text, resolved.values, resolved.explicit)
