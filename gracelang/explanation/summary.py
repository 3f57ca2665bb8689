"""The short table printed at the end of a run."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from gracelang.artifacts.run_report import ExecutedGrasp, RunReport
from gracelang.explanation.tradeoff import tradeoffs
from gracelang.optim.result import OptimizationResult


def summary_table(report: RunReport, result: OptimizationResult | None, rows: int = 10) -> str:
    """Best grasps (U, p per criterion with its threshold where it has one, levels held, outcome,
    firm), the levels the best one gives up and why, then times per stage and the folder."""
    lines = [
        f"{report.rules} on {report.scene} / {report.target}"
        + (f" (task {report.task})" if report.task else "")
        + f": {report.method}, seed {report.seed}"
    ]
    if result is not None and len(result):
        names = list(result.evaluation.criteria)
        labels = [result.evaluation.probability_label(k) for k in range(len(names))]
        header = ["rank", "U", *labels, "levels", "outcome"]
        executed = {g.rank: g for g in report.executed}
        header += ["firm"] if executed else []
        table = [header]
        outcomes = {g.rank: g.category for g in report.executed}
        probs = result.raw_probabilities
        for i in range(min(rows, len(result))):
            table.append(
                [str(i + 1), f"{result.utility[i]:.4f}"]
                + [f"{probs[n][i]:.3f}" for n in names]
                + [str(int(result.level_satisfied[i])), outcomes.get(i + 1, "-")]
                + ([_firm(executed.get(i + 1))] if executed else [])
            )
        widths = [max(len(row[c]) for row in table) for c in range(len(header))]
        lines += [
            "  ".join(cell.rjust(w) for cell, w in zip(row, widths, strict=True)) for row in table
        ]
        lines += [f"trade-off: {t}" for t in tradeoffs(result)]
    if report.infeasible and not report.no_grasp_reason:
        lines.append(f"not every level holds: {report.infeasible}")
    if report.no_grasp_reason:
        lines.append(f"no grasp: {report.no_grasp_reason}")
    elif report.refusal:
        lines.append(f"refused: {report.refusal}")
    elif report.executed:
        lines.append(
            f"executed {len(report.executed)}: {report.successes} succeeded "
            f"({report.firm_successes} firm), top-1 "
            f"{'succeeded' if report.executed[0].success else 'failed'}"
            + (" firmly" if report.executed[0].firm else "")
        )
    if result is not None and float(result.params.get("deadline", 0.0)) > 0:
        ran = f"{result.iterations} of {result.params.get('steps', 0)} iterations ran"
        cut = ", cut short" if result.deadline_cut else ""
        lines.append(f"deadline {float(result.params['deadline']):.2f} s: {ran}{cut}")
    lines.append("time: " + ", ".join(f"{k} {v:.2f} s" for k, v in report.timings.items()))
    if report.files:
        lines.append("wrote: " + ", ".join(written(report.files)))
    return "\n".join(lines)


def written(files: Mapping[str, str]) -> list[str]:
    """The files of `report.files` to name, in order, with the trajectories (two files per
    executed grasp, `trajectory N` and `trajectory N (ros)`) as one entry for their folder."""
    shown: list[str] = []
    motions = [k for k in files if k.startswith("trajectory ") and not k.endswith("(ros)")]
    for key, path in files.items():
        if not key.startswith("trajectory "):
            shown.append(path)
        elif motions and key == motions[0]:
            ros = "its ROS export" if len(motions) == 1 else "their ROS exports"
            n = f"{len(motions)} trajector{'y' if len(motions) == 1 else 'ies'}"
            shown.append(f"{Path(path).parent}{os.sep} ({n} and {ros})")
    return shown


def _firm(g: ExecutedGrasp | None) -> str:
    """ "yes" for a firm success, "no" for another success, "-" otherwise."""
    if g is None or not g.success:
        return "-"
    return "yes" if g.firm else "no"
