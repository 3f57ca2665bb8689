"""Markdown tables of an experiment's rows, laid out as the paper's figures and tables.

Success tables give, per method, the successes among the `top` executed grasps (mean ± standard
deviation over the runs: objects × seeds) and the firm ones among them (gracelang.sim.grip:
held without turning or sliding in the hand), the top-1 success rate and the optimization wall time
(sampling + optimizing); a per-object table and a failure-category table (paper Table IV) follow.
The priorities table gives mean criterion probabilities of the initial samples and of the
returned grasps (paper Table V). `generalize` and `targets` compare two methods on executed
success (`comparison`); `engines` sets each engine's floating-hand verdicts on the executed
grasps beside the arm's and counts the engines' disagreements by cause (`engines_table`).
Every table ends with the agreement metric (`metrics`), the failure breakdown and the outcome
categories. Failed trials (crashed twice) are counted, not averaged in.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from gracelang.experiments.comparison import (
    FAILURE_LINES,
    agreement_table,
    failure_table,
    family_table,
    method_table,
    versus_table,
)
from gracelang.experiments.engines_table import engines_parts
from gracelang.experiments.grid import Experiment
from gracelang.experiments.rowstats import by, md_table, ok_rows, scene_objects, stat, top_mean
from gracelang.experiments.trial import NOT_EXECUTED, TrialRow

CATEGORIES = ("success", "robot_error", "grasp_failure", NOT_EXECUTED, "sim_error")


def success_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    scenes = list(dict.fromkeys(r.scene for r in rows))
    header = ["method", "hierarchy"]
    for s in scenes:
        header += [f"{s}: successes / {experiment.top}", f"{s}: firm / {experiment.top}"]
        header += [f"{s}: top-1", f"{s}: time [s]"]
    header.append("runs (failed)")
    groups = by(rows, lambda r: r.method)
    body = []
    for m in experiment.methods:
        mine = groups.get(m.label, [])
        good = ok_rows(mine)
        line: list[object] = [m.label, good[0].hierarchy if good else ""]
        for s in scenes:
            runs = [r for r in good if r.scene == s]
            top1 = stat(r.top1 for r in runs)
            line += [
                stat(r.successes for r in runs),
                stat(r.firm_successes for r in runs),
                f"{100 * top1.mean:.0f} %" if top1.n else "–",
                stat(r.optimize_seconds or 0.0 for r in runs),
            ]
        line.append(f"{len(mine)} ({len(mine) - len(good)})")
        body.append(line)
    return md_table(header, body)


def object_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    pairs = scene_objects(rows)
    header = ["method", *(f"{s}/{t}" for s, t in pairs)]
    groups = by(ok_rows(rows), lambda r: (r.method, r.scene, r.target))
    body = [
        [m.label, *(stat(r.successes for r in groups.get((m.label, s, t), [])) for s, t in pairs)]
        for m in experiment.methods
    ]
    return md_table(header, body)


def outcome_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """Counts of each outcome among the executed top-k grasps (paper Table IV)."""
    groups = by(ok_rows(rows), lambda r: r.method)
    body = []
    for m in experiment.methods:
        counts = dict.fromkeys(CATEGORIES, 0)
        for r in groups.get(m.label, []):
            for g in r.grasps:
                counts[g.category] = counts.get(g.category, 0) + 1
        body.append([m.label, *counts.values()])
    return md_table(["method", *CATEGORIES], body)


def priorities_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """Per scene: each ordering's mean p of every criterion, initial samples, all R returned
    grasps, the top k, and the paper's Table V beside the top k."""
    good = ok_rows(rows)
    criteria = list(dict.fromkeys(c for r in good for c in r.mean_probabilities))
    paper = {(m, c): v for m, c, v in experiment.paper}
    header = ["ordering", "hierarchy"]
    for c in criteria:
        header += [f"{c}: initial", f"{c}: optimized", f"{c}: top {experiment.top}"]
        header += [f"{c}: paper"] if any(pc == c for _, pc in paper) else []
    header.append(f"successes / {experiment.top}")
    tables = []
    for scene, mine_scene in by(good, lambda r: r.scene).items():
        groups = by(mine_scene, lambda r: r.method)
        body = []
        for m in experiment.methods:
            mine = groups.get(m.label, [])
            line: list[object] = [m.label, mine[0].hierarchy if mine else ""]
            for c in criteria:
                line += [
                    _mean(r.initial_mean_probabilities.get(c) for r in mine),
                    _mean(r.mean_probabilities.get(c) for r in mine),
                    _mean(top_mean(r, c) for r in mine),
                ]
                if any(pc == c for _, pc in paper):
                    line.append(f"{paper[(m.label, c)]:.2f}" if (m.label, c) in paper else "–")
            line.append(stat(r.successes for r in mine))
            body.append(line)
        tables.append(f"### {scene}\n\n" + md_table(header, body))
    return "\n\n".join(tables)


def contrast_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """The gain in mean top-k p of a criterion raised in priority over the ordering that lowers
    it, per scene and per target, beside the paper's gain."""
    good = ok_rows(rows)
    paper = {(m, c): v for m, c, v in experiment.paper}
    pairs = scene_objects(good)
    scenes = list(dict.fromkeys(s for s, _ in pairs))
    header = ["criterion raised", "in", "against", "paper", *scenes]
    header += [f"{s}/{t}" for s, t in pairs]
    body = []
    for criterion, raised, lowered in experiment.contrasts:
        ref = (paper.get((raised, criterion)), paper.get((lowered, criterion)))
        line: list[object] = [criterion, raised, lowered, _gain(*ref)]
        for keep in [*((s, None) for s in scenes), *pairs]:
            mine = [r for r in good if r.scene == keep[0] and keep[1] in (None, r.target)]
            line.append(_gain(*(_top(mine, method, criterion) for method in (raised, lowered))))
        body.append(line)
    return md_table(header, body)


def _top(rows: Sequence[TrialRow], method: str, criterion: str) -> float | None:
    s = stat(v for r in rows if r.method == method if (v := top_mean(r, criterion)) is not None)
    return s.mean if s.n else None


def _gain(raised: float | None, lowered: float | None) -> str:
    if raised is None or lowered is None:
        return "–"
    return f"{raised:.2f} vs {lowered:.2f} ({raised - lowered:+.2f})"


def _mean(values: Iterable[float | None]) -> str:
    s = stat(v for v in values if v is not None)
    return f"{s.mean:.3f}" if s.n else "–"


AGREEMENT_NOTE = (
    "Of the executed grasps whose criteria are all above 0.5, those that failed with a robot "
    "collision or no IK: no IK solution (pre-grasp, approach or lift), a collision at the "
    "pre-grasp, no collision-free motion to the pre-grasp, an arm link hit on the approach, or "
    "another robot error (`gracelang/experiments/metrics.py`). The hand alone hitting on the "
    "approach is shown beside it, not counted; drops and short lifts are in the next table."
)


def markdown(experiment: Experiment, rows: Sequence[TrialRow], preamble: str = "") -> str:
    """The whole `table.md` of an experiment."""
    top = experiment.top
    parts = [f"# {experiment.title}", preamble.strip()] if preamble else [f"# {experiment.title}"]
    if experiment.table == "priorities":
        parts += ["## Mean criterion probabilities", priorities_table(experiment, rows)]
        if experiment.contrasts:
            parts += [
                f"## Raising a criterion: its mean p over the top {top}, raised vs lowered (gain)",
                contrast_table(experiment, rows),
            ]
    elif experiment.table == "engines":
        parts += engines_parts(rows)
    elif experiment.table in ("generalize", "targets"):
        parts += [f"## Executed top-{top} success per method", method_table(experiment, rows)]
        if experiment.table == "generalize":
            parts += [
                f"## Executed top-{top} success per scene family",
                family_table(experiment, rows),
            ]
        if versus := versus_table(experiment, rows):
            parts += [f"## {' vs '.join(experiment.versus)} per scene and target", versus]
    else:
        parts += [
            "## Successes, top-1 and optimization time",
            success_table(experiment, rows),
            f"## Successes / {top} per object (mean ± std over seeds)",
            object_table(experiment, rows),
        ]
    parts += [
        "## Agreement: confident grasps the arm could not reach",
        AGREEMENT_NOTE,
        agreement_table(experiment, rows),
        f"## Why ranked grasps fail (the {FAILURE_LINES} most frequent reasons, top {top})",
        failure_table(experiment, rows),
        "## Outcomes of the executed grasps",
        outcome_table(experiment, rows),
    ]
    return "\n\n".join(p for p in parts if p) + "\n"
