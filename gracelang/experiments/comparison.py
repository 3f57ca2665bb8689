"""Markdown tables that compare methods grasp by grasp: executed success per scene family, one
method against a baseline per scene and target, the agreement metric, the failure breakdown.

The figures come from `metrics` (defined there, the agreement metric included); these functions
only lay them out. `experiment.versus = (method, baseline)` names the pair compared side by side.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from gracelang.experiments.grid import Experiment
from gracelang.experiments.metrics import (
    ARM_FAILURES,
    ARM_ON_APPROACH,
    OTHER_ROBOT_ERROR,
    agreement,
    failures,
    family,
    success,
)
from gracelang.experiments.rowstats import by, md_table, ok_rows, scene_objects, stat
from gracelang.experiments.trial import TrialRow

FAILURE_LINES = 10  # reasons listed in the failure breakdown; the rest are summed


def _labels(experiment: Experiment, rows: Sequence[TrialRow]) -> list[str]:
    """The experiment's methods that have rows, in the experiment's order."""
    present = {r.method for r in rows}
    return [m.label for m in experiment.methods if m.label in present]


def _pair(experiment: Experiment, rows: Sequence[TrialRow]) -> tuple[str, str] | None:
    labels = _labels(experiment, rows)
    if len(experiment.versus) == 2 and all(m in labels for m in experiment.versus):
        return experiment.versus[0], experiment.versus[1]
    return None


def _groups(rows: Sequence[TrialRow]) -> list[tuple[str, list[TrialRow]]]:
    """("all", every row), then one group per scene family when there is more than one."""
    families = by(rows, lambda r: family(r.scene))
    named = [(str(f), mine) for f, mine in families.items()]
    return [("all", list(rows)), *named] if len(named) > 1 else [("all", list(rows))]


def _points(a: float | None, b: float | None) -> str:
    return "–" if a is None or b is None else f"{100 * (a - b):+.0f} points"


def method_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """Per method over every trial: executed success, executed of the top k, optimize time."""
    top = experiment.top
    header = ["method", "hierarchy", "runs (failed)", "success / executed", "firm / executed"]
    header += [f"executed / {top}", f"successes / {top} per run", f"firm / {top} per run"]
    header += ["top-1", "optimize [s]"]
    body = []
    for label in _labels(experiment, rows):
        mine = [r for r in rows if r.method == label]
        good = ok_rows(mine)
        s, top1 = success(good), stat(r.top1 for r in good)
        body.append(
            [
                label,
                good[0].hierarchy if good else "",
                f"{len(mine)} ({len(mine) - len(good)})",
                s,
                s.firm_text(),
                f"{s.executed} / {s.slots}",
                stat(r.successes for r in good),
                stat(r.firm_successes for r in good),
                f"{100 * top1.mean:.0f} %" if top1.n else "–",
                stat(r.optimize_seconds or 0.0 for r in good),
            ]
        )
    return md_table(header, body)


def family_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """Executed success of every method side by side, over all scenes and per family."""
    labels, pair = _labels(experiment, rows), _pair(experiment, rows)
    header = ["scenes", "runs per method", *(f"{m}: success / executed" for m in labels)]
    header += [f"{m}: firm / executed" for m in labels]
    header += [f"{pair[0]} − {pair[1]}"] if pair else []
    body = []
    for name, mine in _groups(ok_rows(rows)):
        runs = by(mine, lambda r: r.method)
        figures = {m: success(runs.get(m, [])) for m in labels}
        line: list[object] = [name, len({(r.scene, r.target, r.seed) for r in mine})]
        line += [figures[m] for m in labels]
        line += [figures[m].firm_text() for m in labels]
        if pair:
            line.append(_points(figures[pair[0]].rate, figures[pair[1]].rate))
        body.append(line)
    return md_table(header, body)


def versus_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """Per scene and target: the method's and the baseline's successes out of k, summed over
    seeds (not executed counts as not succeeded), flagged where the method is below."""
    pair = _pair(experiment, rows)
    if pair is None:
        return ""
    a, b = pair
    good = ok_rows(rows)
    header = ["scene", "target", "seeds"]
    header += [f"{m}: successes / {experiment.top}·seeds" for m in pair]
    header += [f"{m}: success / executed" for m in pair]
    header += [f"{a} − {b}", "below"]
    groups = by(good, lambda r: (r.method, r.scene, r.target))
    body, below, apart = [], [], []
    for scene, target in scene_objects(good):
        fa, fb = (success(groups.get((m, scene, target), [])) for m in pair)
        seeds = {r.seed for r in good if r.scene == scene and r.target == target}
        low = fa.slots == fb.slots and fa.successes < fb.successes
        below += [f"{scene}/{target}"] if low else []
        apart += [f"{scene}/{target}"] if fa.slots != fb.slots else []
        counts = [f"{f.successes} / {f.slots}" for f in (fa, fb)]
        gap = f"{fa.successes - fb.successes:+d}"
        body.append([scene, target, len(seeds), *counts, fa, fb, gap, "**below**" if low else ""])
    compared = len(body) - len(apart)
    summary = f"{a} ≥ {b} on {compared - len(below)} of {compared} scene/target pairs" + (
        f"; below on {', '.join(below)}." if below else "."
    )
    if apart:  # a trial missing or failed on one side: the sums are not comparable
        summary += f" Not compared (unequal trials): {', '.join(apart)}."
    return summary + "\n\n" + md_table(header, body)


def agreement_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """The agreement metric (see `metrics`) per method, over all scenes and per family."""
    kinds = [k for k, _ in ARM_FAILURES] + [ARM_ON_APPROACH, OTHER_ROBOT_ERROR]
    header = ["method", "scenes", "executed with all p > 0.5", "robot collision or no IK", "rate"]
    header += [*kinds, "hand hit on the approach (not counted)", "failed for any reason"]
    body = []
    for label in _labels(experiment, rows):
        for name, mine in _groups(ok_rows(r for r in rows if r.method == label)):
            ag = agreement(mine)
            rate = f"{100 * ag.rate:.1f} %" if ag.rate is not None else "–"
            line: list[object] = [label, name, ag.confident, ag.arm_failed, rate]
            body.append([*line, *(ag.kinds.get(k, 0) for k in kinds), ag.approach, ag.failed])
    return md_table(header, body)


def failure_table(experiment: Experiment, rows: Sequence[TrialRow]) -> str:
    """The most frequent reasons why a ranked grasp did not succeed, counted per method."""
    labels = _labels(experiment, rows)
    counts = {m: failures(r for r in rows if r.method == m) for m in labels}
    total = sum(counts.values(), Counter())
    if not total:
        return "No ranked grasp failed."
    header = ["category", "reason", *labels, "all"]
    ranked = total.most_common()
    body: list[list[object]] = [
        [category, reason or "–", *(counts[m][(category, reason)] for m in labels), n]
        for (category, reason), n in ranked[:FAILURE_LINES]
    ]
    rest = ranked[FAILURE_LINES:]
    if rest:
        others = [sum(counts[m][key] for key, _ in rest) for m in labels]
        body.append(["", f"({len(rest)} other reasons)", *others, sum(n for _, n in rest)])
    return md_table(header, body)
