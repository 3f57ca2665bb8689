"""Human-readable dumps of a compiled hierarchy: the explanation, the IR, the canonical JSON."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping

from gracelang.compiler.cases import cases, conditions_of, describe
from gracelang.compiler.ir import DEFAULT_THRESHOLD, CriterionNode, HierarchySpec, Level
from gracelang.lang.conditions import Condition, Situation
from gracelang.schema.params import ParamValue

MAX_CASES = 12  # situations listed by `explain` for a conditional hierarchy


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


def _threshold(node: CriterionNode) -> str:
    return f" >= {node.threshold:g}" if node.threshold != DEFAULT_THRESHOLD else ""


def _when(condition: Condition | None) -> str:
    return f" when {condition.text()}" if condition is not None else ""


def _declared_when(node: CriterionNode) -> str:
    return f" (declared when {node.condition.text()})" if node.condition is not None else ""


def _level_text(level: Level) -> str:
    members = " and ".join(f"{c.name}{_threshold(c)}{_declared_when(c)}" for c in level.criteria)
    return members + _when(level.condition)


def utility_formula(spec: HierarchySpec) -> str:
    n = spec.n_levels
    terms = []
    for level in spec.levels:
        weight = 2 ** (n - level.index)
        product = "·".join(f"p({name})" for name in level.names)
        terms.append(f"{weight}·{product}")
    formula = f"U(g) = {' + '.join(terms)} − {2**n}"
    if spec.requirements:
        formula += f" (− {2**n} more for a grasp that fails a requirement)"
    return formula


def lower_bound_formula(spec: HierarchySpec) -> str:
    n = spec.n_levels
    constant = math.log(n) + sum(n - i for i in range(1, n + 1)) * math.log(2) / n
    logs = " + ".join(f"log p({name})" for name in spec.criterion_names)
    formula = f"L(g) = {constant:.6g} + (1/{n})·[{logs}]"
    for name in spec.requirement_names:
        formula += f" + log p({name})"
    return formula


def _thresholds_lines(spec: HierarchySpec) -> list[str]:
    shown = {c.name: c.threshold for c in spec.columns if c.threshold != DEFAULT_THRESHOLD}
    if not shown:
        return []
    width = max(len(name) for name in shown)
    lines = [
        "",
        "thresholds (met when p > θ, so the levels held; U and L use p as it is):",
    ]
    for name, theta in shown.items():
        logit = math.log(theta) - math.log1p(-theta)
        lines.append(f"  {name:<{width}}  θ = {theta:g}  (met where its logit > {logit:.4g})")
    return lines


def _requirements_lines(spec: HierarchySpec) -> list[str]:
    if not spec.requirements:
        return []
    lines = [
        "",
        "requirements (outside the ranking; a grasp that fails one ranks below every grasp "
        "that meets them all):",
    ]
    lines += [f"  require {r.name}{_threshold(r)}{_when(r.condition)}" for r in spec.requirements]
    return lines


def _ranking_lines(spec: HierarchySpec) -> list[str]:
    n = spec.n_levels
    lines = ["levels (1 is the most important; a level outranks all levels below it):"]
    for level in spec.levels:
        lines.append(f"  {level.index}  weight {2 ** (n - level.index):<6} {_level_text(level)}")
    lines += _requirements_lines(spec)
    lines += _thresholds_lines(spec)
    return [
        *lines,
        "",
        "utility (negative expected rank):",
        f"  {utility_formula(spec)}",
        f"  range −{2**n} (no level holds) .. −1 (every level holds)",
        "lower bound used for gradient steps (Jensen, L ≤ log(U + 2^N)):",
        f"  {lower_bound_formula(spec)}",
    ]


def _case_lines(spec: HierarchySpec) -> list[str]:
    conditions = conditions_of(spec)
    lines = [
        "",
        "in each situation (a priority whose condition fails is left out, the rest "
        "renumbered 1..N):",
    ]
    found = cases(spec)
    for case in found[:MAX_CASES]:
        where = "otherwise" if case.otherwise else describe(case.situations, conditions)
        if case.spec is None:
            lines.append(f"  {where}: no priority applies (an error when evaluating)")
            continue
        special = case.spec
        levels = " > ".join(" and ".join(lv.names) for lv in special.levels)
        requires = (
            f"; requires {', '.join(special.requirement_names)}" if special.requirements else ""
        )
        lines.append(f"  {where}: {levels}{requires}  (spec {special.spec_hash[:12]})")
        lines.append(f"    {utility_formula(special)}")
    if len(found) > MAX_CASES:
        lines.append(f"  ... and {len(found) - MAX_CASES} more")
    return lines


def _conditional_lines(spec: HierarchySpec) -> list[str]:
    lines = ["priorities (1 is the most important; each applies where its `when` holds):"]
    for level in spec.levels:
        lines.append(f"  {level.index}  {_level_text(level)}")
    lines += _requirements_lines(spec)
    lines += _thresholds_lines(spec)
    return lines + _case_lines(spec)


def explain(spec: HierarchySpec) -> str:
    """The levels, U with its weights, L, and each criterion's parameters in SI; for a spec
    with conditions, the priorities as written and the hierarchy of each situation."""
    lines = [f"hierarchy {spec.name}  ({spec.path}, spec {spec.spec_hash[:12]})", ""]
    lines += _conditional_lines(spec) if spec.conditional else _ranking_lines(spec)
    lines += ["", "criteria (SI units; * = default):"]
    nodes = list({c.name: c for c in spec.columns}.values())
    width = max(len(c.name) for c in nodes)
    bwidth = max(len(c.backend) for c in nodes)
    for node in nodes:
        params = _params(dict(node.params), _units_of(node), node.explicit)
        lines.append(f"  {node.name:<{width}}  {node.backend:<{bwidth}}  {params}")
    opt = spec.optimize
    units = {"sigma_translation": "m", "sigma_rotation": "rad"}
    lines += ["", f"optimize {opt.method}: {_params(dict(opt.params), units, opt.explicit)}"]
    return "\n".join(lines)


def _node_ir(node: CriterionNode) -> str:
    args = ", ".join(f"{k}={format_value(v)}" for k, v in node.params.items())
    return f"{node.name} := {node.backend}({args}){_threshold(node)}{_when(node.condition)}"


def ir_text(spec: HierarchySpec) -> str:
    """One line per level and criterion: the lowered form, for diffs and debugging."""
    lines = [f"hierarchy {spec.name} levels={spec.n_levels} spec={spec.spec_hash}"]
    for level in spec.levels:
        if spec.conditional:
            lines.append(f"priority {level.index}{_when(level.condition)}")
        else:
            lines.append(f"level {level.index} weight={2 ** (spec.n_levels - level.index)}")
        lines += [f"  {_node_ir(node)}" for node in level.criteria]
    lines += [f"require {_node_ir(node)}" for node in spec.requirements]
    args = ", ".join(f"{k}={format_value(v)}" for k, v in spec.optimize.params.items())
    lines.append(f"optimize {spec.optimize.method}({args})")
    return "\n".join(lines)


def _situation_data(situation: Situation) -> dict:
    return {"task": situation.task, "kind": situation.kind, "parts": sorted(situation.parts)}


def canonical_json(spec: HierarchySpec) -> str:
    """The canonical form with its hash; for a conditional spec also each situation's
    specialization (`situations`: one entry per distinct hierarchy, the situations it serves)."""
    data: dict = {"name": spec.name, "spec_hash": spec.spec_hash, **spec.canonical()}
    if spec.conditional:
        data["situations"] = [
            {
                "situations": [_situation_data(s) for s in case.situations],
                "otherwise": case.otherwise,
                "spec_hash": case.spec.spec_hash if case.spec else None,
                **(case.spec.canonical() if case.spec else {"levels": []}),
            }
            for case in cases(spec)
        ]
    return json.dumps(data, indent=2)
