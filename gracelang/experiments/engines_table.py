"""The tables of `gracec bench engines`: the executed grasps judged by each engine's floating hand.

Each executed grasp of a trial carries one verdict per engine (`GraspRecord.engines`) and the
cause of their disagreement, if any (`GraspRecord.disagreement`, from
gracelang.sim.engines.disagreement), and how deep the object reaches between the pads
(`GraspRecord.pad_depth`). The judge is the floating hand on the target alone, not the arm in the
scene; the arm's own outcome in PyBullet is shown beside it for reference.
"""

from __future__ import annotations

import math
import statistics
from collections import Counter
from collections.abc import Iterable, Sequence

from gracelang.experiments.rowstats import md_table, ok_rows, scene_objects
from gracelang.experiments.trial import EngineRecord, GraspRecord, TrialRow

ARM = "arm in the scene (PyBullet)"
SHALLOW = 0.005  # [m] of the object between the pads: a pinch by the pads' last millimetres
JUDGE_NOTE = (
    "The judge is the floating hand on the target object alone (its convex pieces, mass and "
    "friction, at the pose the run planned on), not the arm in the scene: the arm is not "
    "modelled in MuJoCo. Held: both fingers on the object after the shake; firm: held, turned "
    "< 15° and slid < 1 cm in the grip. The arm's own outcome is the first line."
)


DEPTH_NOTE = (
    "The object between the pads: how far the object reaches from the fingertips towards the "
    "palm between the pads (gracelang.sim.engines.pad_depth)."
)


def judged(rows: Sequence[TrialRow]) -> list[tuple[TrialRow, GraspRecord]]:
    """Every executed grasp that carries the engines' verdicts, with its trial's row."""
    return [(r, g) for r in ok_rows(rows) for g in r.grasps if g.engines]


def engines_of(rows: Sequence[TrialRow]) -> list[str]:
    """The engines the verdicts name, in the order the trials recorded them."""
    return list(dict.fromkeys(e.engine for _, g in judged(rows) for e in g.engines))


def verdict(g: GraspRecord, engine: str) -> EngineRecord | None:
    return next((e for e in g.engines if e.engine == engine), None)


def _share(count: int, total: int) -> str:
    return f"{count} ({100 * count / total:.0f} %)" if total else "–"


def judge_table(rows: Sequence[TrialRow]) -> str:
    """Per judge (the arm, then each engine): the grasps judged, held and firm among them,
    and firm among all ranked top-k grasps (a grasp not executed counts as a failure)."""
    pairs = judged(rows)
    ranked = sum(r.top for r in ok_rows(rows))
    n = len(pairs)
    header = ["judge", "grasps judged", "held", "firm", f"firm / ranked ({ranked})"]
    arm_held = sum(g.success for _, g in pairs)
    arm_firm = sum(g.firm for _, g in pairs)
    body: list[list[object]] = [[ARM, n, _share(arm_held, n), _share(arm_firm, n), arm_firm]]
    for engine in engines_of(rows):
        verdicts = [v for _, g in pairs if (v := verdict(g, engine)) is not None]
        held, firm = sum(v.success for v in verdicts), sum(v.firm for v in verdicts)
        k = len(verdicts)
        body.append([f"floating hand, {engine}", k, _share(held, k), _share(firm, k), firm])
    return md_table(header, body)


def agreement_table(rows: Sequence[TrialRow]) -> str:
    """How often the two engines' verdicts agree on held and on firm."""
    pairs = [g for _, g in judged(rows) if len(g.engines) == 2]
    n = len(pairs)
    held = sum(g.engines[0].success == g.engines[1].success for g in pairs)
    firm = sum(g.engines[0].firm == g.engines[1].firm for g in pairs)
    both = sum(g.disagreement is None for g in pairs)
    body = [["held", _share(held, n)], ["firm", _share(firm, n)], ["both", _share(both, n)]]
    return md_table([f"engines agree on ({n} grasps)", "grasps"], body)


def cause_table(rows: Sequence[TrialRow]) -> str:
    """The disagreements counted by cause, the most frequent first, each with the median depth
    of the object between the pads (agreeing grasps last, for comparison)."""
    grasps = [g for _, g in judged(rows)]
    causes = Counter(g.disagreement for g in grasps if g.disagreement)
    if not causes:
        return "The engines agree on every judged grasp."
    body = [
        [cause, count, _median_mm(g.pad_depth for g in grasps if g.disagreement == cause)]
        for cause, count in causes.most_common()
    ]
    agree = [g for g in grasps if g.disagreement is None]
    body.append(["(they agree)", len(agree), _median_mm(g.pad_depth for g in agree)])
    return md_table(["disagreement", "grasps", "object between the pads, median"], body)


def depth_table(rows: Sequence[TrialRow]) -> str:
    """Shallow pinches (less than SHALLOW of the object between the pads) against the rest:
    how many disagree."""
    depths = [(g, g.pad_depth) for _, g in judged(rows) if len(g.engines) == 2]
    known = [(g, d) for g, d in depths if d is not None]
    body = []
    for label, mine in (
        (f"< {SHALLOW * 1000:.0f} mm", [g for g, d in known if d < SHALLOW]),
        (f"≥ {SHALLOW * 1000:.0f} mm", [g for g, d in known if d >= SHALLOW]),
    ):
        held = sum(g.engines[0].success != g.engines[1].success for g in mine)
        firm = sum(g.engines[0].firm != g.engines[1].firm for g in mine)
        body.append([label, len(mine), _share(held, len(mine)), _share(firm, len(mine))])
    header = ["object between the pads", "grasps", "disagree on held", "disagree on firm"]
    return md_table(header, body)


def _median_mm(depths: Iterable[float | None]) -> str:
    known = sorted(d for d in depths if d is not None)
    return f"{1000 * statistics.median(known):.1f} mm" if known else "–"


def target_table(rows: Sequence[TrialRow]) -> str:
    """Per scene and target: grasps judged, then held and firm by the arm and each engine."""
    engines = engines_of(rows)
    header = ["scene/target", "judged", "arm held", "arm firm"]
    for engine in engines:
        header += [f"{engine} held", f"{engine} firm"]
    header.append("disagree")
    pairs = judged(rows)
    body = []
    for scene, target in scene_objects(ok_rows(rows)):
        mine = [g for r, g in pairs if (r.scene, r.target) == (scene, target)]
        line: list[object] = [f"{scene}/{target}", len(mine)]
        line += [sum(g.success for g in mine), sum(g.firm for g in mine)]
        for engine in engines:
            verdicts = [v for g in mine if (v := verdict(g, engine)) is not None]
            line += [sum(v.success for v in verdicts), sum(v.firm for v in verdicts)]
        line.append(sum(g.disagreement is not None for g in mine))
        body.append(line)
    return md_table(header, body)


def describe(e: EngineRecord) -> str:
    """One verdict in a few words: what happened and, where the hand closed, the grip."""
    if e.rotation is None or e.slip is None:
        return e.detail
    firm = "firm" if e.firm else ", ".join(e.failures) or "not held"
    return f"{e.detail}; {math.degrees(e.rotation):.1f}°, {e.slip * 100:.2f} cm ({firm})"


def disagreement_list(rows: Sequence[TrialRow]) -> str:
    """Every disagreeing grasp with each engine's verdict and the arm's outcome."""
    lines = []
    for r, g in judged(rows):
        if g.disagreement is None:
            continue
        depth = (
            f" ({g.pad_depth * 1000:.1f} mm between the pads)" if g.pad_depth is not None else ""
        )
        lines.append(f"- {r.scene}/{r.target} seed {r.seed} #{g.rank}: {g.disagreement}{depth}")
        lines += [f"  - {e.engine}: {describe(e)}" for e in g.engines]
        lines.append(f"  - arm: {g.detail}")
    return "\n".join(lines)


def engines_parts(rows: Sequence[TrialRow]) -> list[str]:
    """The sections of an engines experiment's table.md, headings included."""
    parts = [
        "## Held and firm per judge",
        JUDGE_NOTE,
        judge_table(rows),
        "## Agreement of the engines",
        agreement_table(rows),
        "## Disagreements by cause",
        DEPTH_NOTE,
        cause_table(rows),
        depth_table(rows),
        "## Per scene and target",
        target_table(rows),
    ]
    if listing := disagreement_list(rows):
        parts += ["## Each disagreement", listing]
    return parts
