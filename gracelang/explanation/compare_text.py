"""The comparison of two hierarchies as text (side by side) and as a JSON-ready dict."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from gracelang.runner.compare_job import Comparison, Side


def _criteria(comparison: Comparison) -> list[str]:
    a, b = comparison.sides
    return list(dict.fromkeys([*a.result.evaluation.criteria, *b.result.evaluation.criteria]))


def _outcomes(side: Side) -> dict[int, str]:
    return {g.rank: g.category for g in side.report.executed}


def _cells(side: Side, i: int, criteria: list[str]) -> list[str]:
    if i >= side.top(side.report.grasps_found):
        return ["", *("" for _ in criteria), "", "", ""]
    p = side.result.raw_probabilities
    return [
        f"{side.result.utility[i]:.3f}",
        *(f"{p[c][i]:.2f}" if c in p else "-" for c in criteria),
        str(int(side.result.level_satisfied[i])),
        (side.parts[i] if i < len(side.parts) else None) or "-",
        _outcomes(side).get(i + 1, "-"),
    ]


def comparison_text(comparison: Comparison) -> str:
    """Header, the top grasps of A and B side by side, what moved, trade-offs, times, files."""
    if not comparison.sides:
        reason = comparison.no_grasp_reason or "nothing to compare"
        return f"compare on {comparison.scene} / {comparison.target}: no grasp ({reason})"
    req, (a, b) = comparison.request, comparison.sides
    criteria = _criteria(comparison)
    short = {c: c[:9] for c in criteria}
    lines = [
        f"compare on {comparison.scene} / {comparison.target}: {a.report.method}, seed "
        f"{req.seed}, both from the same {len(a.result.initial.logits)} samples",
    ]
    lines += [f"  {s.label}: {s.report.rules}  ({s.levels})" for s in (a, b)]
    k = req.top
    per_side = ["U", *(f"p({short[c]})" for c in criteria), "lv", "part", "outcome"]
    header = ["rank", *(f"A {h}" for h in per_side), *(f"B {h}" for h in per_side), "moved"]
    table = [header]
    m = comparison.moves
    assert m is not None  # both sides were optimized
    for i in range(max(a.top(k), b.top(k))):
        moved = (
            f"{1000 * m.translation[i]:.0f} mm {math.degrees(m.rotation[i]):.0f}°"
            if i < len(m.translation)
            else ""
        )
        table.append([str(i + 1), *_cells(a, i, criteria), *_cells(b, i, criteria), moved])
    widths = [max(len(row[c]) for row in table) for c in range(len(header))]
    lines += [
        "  ".join(cell.rjust(w) for cell, w in zip(row, widths, strict=True)) for row in table
    ]
    lines += [_means_line(s, criteria, k) for s in (a, b)]
    lines.append(_moves_line(comparison))
    lines += [f"parts held by {s.label}: {_parts(s)}" for s in (a, b)]
    for s in (a, b):
        lines += [f"trade-off {s.label}: {t}" for t in s.tradeoffs] or [
            f"trade-off {s.label}: none (the best grasp keeps every level)"
        ]
    for s in (a, b):
        if s.report.no_grasp_reason:
            lines.append(f"executed {s.label}: no grasp ({s.report.no_grasp_reason})")
        elif s.report.executed:
            lines.append(
                f"executed {s.label}: {s.report.successes} of {len(s.report.executed)} succeeded"
                f" ({s.report.firm_successes} firm)"
            )
    lines.append("time: " + ", ".join(f"{n} {t:.2f} s" for n, t in comparison.timings.items()))
    if comparison.files:
        lines.append("wrote: " + ", ".join(comparison.files.values()))
    return "\n".join(lines)


def _means_line(side: Side, criteria: list[str], k: int) -> str:
    means = side.mean_top(k)
    cells = ", ".join(f"{c} {means[c]:.3f}" for c in criteria if c in means)
    return f"mean p over the top {side.top(k)} of {side.label}: {cells}"


def _moves_line(comparison: Comparison) -> str:
    m = comparison.moves
    if m is None or not len(m.translation):
        return "moved: nothing to compare"
    return (
        f"moved: i-th grasps median {1000 * np.median(m.translation):.0f} mm "
        f"{math.degrees(float(np.median(m.rotation))):.0f}° (max {1000 * m.translation.max():.0f}"
        f" mm); A's to their nearest in B median {1000 * np.median(m.nearest_translation):.0f} "
        f"mm {math.degrees(float(np.median(m.nearest_rotation))):.0f}°"
    )


def _parts(side: Side) -> str:
    counts: dict[str, int] = {}
    for part in side.parts:
        counts[part or "none"] = counts.get(part or "none", 0) + 1
    return ", ".join(f"{p} {n}" for p, n in sorted(counts.items(), key=lambda pn: -pn[1])) or "-"


def comparison_dict(comparison: Comparison) -> dict[str, Any]:
    """Everything of the text, as data (`--emit json`, compare.json)."""
    req, m = comparison.request, comparison.moves
    return {
        "scene": comparison.scene,
        "target": comparison.target,
        "seed": req.seed,
        "top": req.top,
        "sides": [_side_dict(s, req.top) for s in comparison.sides],
        "moves": None
        if m is None
        else {
            "translation": m.translation.tolist(),
            "rotation": m.rotation.tolist(),
            "nearest": m.nearest.tolist(),
            "nearest_translation": m.nearest_translation.tolist(),
            "nearest_rotation": m.nearest_rotation.tolist(),
        },
        "timings": comparison.timings,
        "folder": str(comparison.folder),
        "files": comparison.files,
    }


def _side_dict(side: Side, k: int) -> dict[str, Any]:
    r = side.result
    outcomes = {g.rank: g for g in side.report.executed}
    grasps = []
    for i in range(side.top(k)):
        g = outcomes.get(i + 1)
        grasps.append(
            {
                "rank": i + 1,
                "utility": float(r.utility[i]),
                "probabilities": {c: float(p[i]) for c, p in r.probabilities.items()},
                "level_satisfied": int(r.level_satisfied[i]),
                "part": side.parts[i] if i < len(side.parts) else None,
                "outcome": g.category if g else None,
                "success": g.success if g else None,
                "firm": g.firm if g else None,
                "T_world_grasp": r.grasps[i].tolist(),
            }
        )
    return {
        "label": side.label,
        "rules": side.report.rules,
        "name": Path(side.report.rules).stem,
        "levels": side.levels,
        "method": side.report.method,
        "params": side.report.params,
        "mean_top_probabilities": side.mean_top(k),
        "tradeoffs": [str(t) for t in side.tradeoffs],
        "executed": len(side.report.executed),
        "successes": side.report.successes,
        "firm_successes": side.report.firm_successes,
        "no_grasp_reason": side.report.no_grasp_reason,
        "grasps": grasps,
    }
