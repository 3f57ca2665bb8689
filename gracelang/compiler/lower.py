"""Lowering: the checked program becomes a `HierarchySpec` (levels of criterion nodes).

Each use of a criterion becomes a node with its threshold (the one written at the use, else the
declaration's, else 0.5) and the condition of its declaration; a priority keeps its own
condition, and a requirement's node gets both its statement's and its declaration's.
"""

from __future__ import annotations

from pathlib import Path

from gracelang.compiler.ir import (
    DEFAULT_THRESHOLD,
    CriterionNode,
    HierarchySpec,
    Level,
    OptimizeSpec,
)
from gracelang.lang import ast
from gracelang.lang.checks import CheckState
from gracelang.lang.conditions import Condition, conjoin
from gracelang.schema.methods import DEFAULT_METHOD, METHOD_LOOKUP
from gracelang.schema.params import ParamValue, SchemaLookup


def default_name(path: str) -> str:
    stem = Path(path).stem
    return stem if path != "<string>" and stem.isidentifier() else "main"


def lower(state: CheckState) -> HierarchySpec:
    """Build the spec; only called when the checks found no errors."""
    headers = state.items(ast.HierarchyDecl)
    name = headers[0].name.text if headers else default_name(state.path)
    levels = tuple(
        _level(state, decl) for index in sorted(state.levels) for decl in state.levels[index]
    )
    requirements = tuple(
        _node(state, decl.member, state.plain(decl.condition))
        for decl in state.items(ast.RequireDecl)
    )
    warnings = tuple(d for d in state.sink.sorted() if d.severity == "warning")
    return HierarchySpec(name, levels, _optimize(state), state.path, warnings, requirements)


def _level(state: CheckState, decl: ast.PriorityDecl) -> Level:
    nodes = tuple(_node(state, member) for member in decl.members)
    return Level(decl.level, nodes, state.plain(decl.condition))


def _node(state: CheckState, member: ast.Member, where: Condition | None = None) -> CriterionNode:
    """The node of one use of a criterion; `where`: the condition of its `require`."""
    declared = state.criteria[member.name.text]
    resolved = state.arguments[member.name.text]
    written = member.threshold or declared.decl.threshold
    threshold = written.value.value if written is not None else DEFAULT_THRESHOLD
    return CriterionNode(
        member.name.text,
        declared.decl.backend.text,
        resolved.values,
        resolved.explicit,
        declared.path,
        declared.decl.span,
        threshold,
        conjoin(where, state.plain(declared.decl.condition)),
    )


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
