"""Human-readable dumps of a compiled hierarchy: the explanation, the IR, the canonical JSON."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping

from gracelang.compiler.ir import CriterionNode, HierarchySpec
from gracelang.schema.params import ParamValue


def format_value(value: ParamValue, unit: str | None = None) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    text = f"{value:g}"
    return f"{text} {unit}" if unit else text


def _params(
    node_params: dict[str, ParamValue], units: Mapping[str, str | None], explicit: frozenset[str]
) -> str:
    parts = []
    for name, value in node_params.items():
        mark = "" if name in explicit else "*"
        parts.append(f"{name} = {format_value(value, units.get(name))}{mark}")
    return ", ".join(parts) if parts else "(no parameters)"


def _units_of(node: CriterionNode) -> dict[str, str | None]:
    from gracelang.criteria.registry import REGISTRY

    schema = REGISTRY.schema(node.backend)
    if schema is None:
        return {}
    return {p.name: {"length": "m", "angle": "rad"}.get(p.kind) for p in schema.params}


def utility_formula(spec: HierarchySpec) -> str:
    n = spec.n_levels
    terms = []
    for level in spec.levels:
        weight = 2 ** (n - level.index)
        product = "·".join(f"p({name})" for name in level.names)
        terms.append(f"{weight}·{product}")
    return f"U(g) = {' + '.join(terms)} − {2**n}"


def lower_bound_formula(spec: HierarchySpec) -> str:
    n = spec.n_levels
    constant = math.log(n) + sum(n - i for i in range(1, n + 1)) * math.log(2) / n
    logs = " + ".join(f"log p({name})" for name in spec.criterion_names)
    return f"L(g) = {constant:.6g} + (1/{n})·[{logs}]"


def explain(spec: HierarchySpec) -> str:
    """The levels, U with its weights, L, and each criterion's parameters in SI."""
    n = spec.n_levels
    lines = [
        f"hierarchy {spec.name}  ({spec.path}, spec {spec.spec_hash[:12]})",
        "",
        "levels (1 is the most important; a level outranks all levels below it):",
    ]
    for level in spec.levels:
        lines.append(
            f"  {level.index}  weight {2 ** (n - level.index):<6} {' and '.join(level.names)}"
        )
    lines += [
        "",
        "utility (negative expected rank):",
        f"  {utility_formula(spec)}",
        f"  range −{2**n} (no level holds) .. −1 (every level holds)",
        "lower bound used for gradient steps (Jensen, L ≤ log(U + 2^N)):",
        f"  {lower_bound_formula(spec)}",
        "",
        "criteria (SI units; * = default):",
    ]
    width = max(len(c.name) for c in spec.criteria)
    bwidth = max(len(c.backend) for c in spec.criteria)
    for node in spec.criteria:
        params = _params(dict(node.params), _units_of(node), node.explicit)
        lines.append(f"  {node.name:<{width}}  {node.backend:<{bwidth}}  {params}")
    opt = spec.optimize
    units = {"sigma_translation": "m", "sigma_rotation": "rad"}
    lines += ["", f"optimize {opt.method}: {_params(dict(opt.params), units, opt.explicit)}"]
    return "\n".join(lines)


def ir_text(spec: HierarchySpec) -> str:
    """One line per level and criterion: the lowered form, for diffs and debugging."""
    lines = [f"hierarchy {spec.name} levels={spec.n_levels} spec={spec.spec_hash}"]
    for level in spec.levels:
        lines.append(f"level {level.index} weight={2 ** (spec.n_levels - level.index)}")
        for node in level.criteria:
            args = ", ".join(f"{k}={format_value(v)}" for k, v in node.params.items())
            lines.append(f"  {node.name} := {node.backend}({args})")
    args = ", ".join(f"{k}={format_value(v)}" for k, v in spec.optimize.params.items())
    lines.append(f"optimize {spec.optimize.method}({args})")
    return "\n".join(lines)


def canonical_json(spec: HierarchySpec) -> str:
    return json.dumps(
        {"name": spec.name, "spec_hash": spec.spec_hash, **spec.canonical()}, indent=2
    )
