"""Whether the criteria and the executor agree: the executed grasps that every criterion calls
feasible, and how many of them get a planned path and execute without a collision of the arm.

    python benchmarks/bench_agreement.py          # plan.grace on shelf, diner, box, bowl
    python benchmarks/bench_agreement.py --rules rules/sec.grace \
        --scenes gen-shelf:700-702 gen-table:700-702 gen-box:700-702 --json agreement.json

Each scene is one run of the main job (`gracec RULES --scene S --seed 0`, top 10 executed, no
pictures, one process; `--motion tracked` for the executor's tracked motion), its executed
grasps read as `gracec bench` reads them (GraspRecord: the run's own p' of each ranked
criterion, 1/2 at its threshold). Of those the criteria call feasible (every p' > 1/2:
`gracelang.experiments.metrics.confident`), each outcome is one of (`classify`):

- **disagree**: what the agreement metric of `gracec bench` counts
  (`metrics.arm_failure`: no IK for the pre-grasp, along the approach or for the lift, the
  pre-grasp in collision, no collision-free path from home, an arm link hit on the approach,
  any other `robot_error` such as no room to take the object away or home in collision), and
  `disturbed` (tracked motion only: something knocked on the way in). The arm got no planned
  path, or hit something getting there.
- **agree**: the executor planned the way and went in without the arm hitting anything:
  `success`; a `grasp_failure` after the hand closed (dropped, not risen, still touching, not
  moved away), which is the grasp's quality, `stability.net`'s question, not the motion's; and
  a collision of the hand or fingers alone on the last 5 cm of the approach, which is
  `collision.boxes`' question (listed beside, as `gracec bench` lists it).
- **not a motion case**: `sim_error` (PyBullet failed); left out of the share.

Prints a table per scene, the share that agree, the disagreements grouped by cause and each
one with its detail and the lowest p' among its criteria, then what was listed beside;
`--json OUT` writes every record.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path

from gracelang.experiments.metrics import APPROACH, arm_failure, confident
from gracelang.experiments.scenesets import expand_scenes
from gracelang.experiments.trial import GraspRecord

AGREE, DISAGREE, EXCLUDED = "agree", "disagree", "not a motion case"
QUALITY = "grasp_failure: after closing (grasp quality)"
HAND_ON_APPROACH = "grasp_failure: the hand alone hit on the approach"


def classify(g: GraspRecord) -> tuple[str, str]:
    """(verdict, cause) of one executed grasp's outcome: AGREE, DISAGREE or EXCLUDED (see the
    module doc), and the cause, e.g. "robot_error: no free motion"."""
    if not g.executed or g.category in ("sim_error", "no_grasp"):
        return EXCLUDED, g.category
    kind = arm_failure(g)
    if kind is not None:
        return DISAGREE, f"{g.category}: {kind}"
    if g.category == "disturbed":
        return DISAGREE, "disturbed: knocked on the way in"
    if g.success:
        return AGREE, "success"
    if g.detail.startswith(APPROACH):
        return AGREE, HAND_ON_APPROACH
    return AGREE, QUALITY


@dataclass(frozen=True)
class Record:
    """One executed grasp of a scene's run."""

    scene: str
    grasp: GraspRecord

    @property
    def feasible(self) -> bool:
        return confident(self.grasp)

    @property
    def verdict(self) -> tuple[str, str]:
        return classify(self.grasp)


def run_scene(
    rules: Path, scene: str, top: int, seed: int, out: Path, motion: str = "kinematic"
) -> list[Record]:
    """The records of one run of the main job on `scene` (its top `top` grasps executed)."""
    from _runs import run_on_scene

    outcome = run_on_scene(rules, scene, top, seed, out, workers=1, motion=motion)
    result = outcome.result
    if result is None or not outcome.report.executed:
        return []
    p = result.probabilities  # name -> (R,) p'
    records = []
    for g in outcome.report.executed:
        i = g.rank - 1
        record = GraspRecord(
            rank=g.rank, utility=g.utility, probabilities={k: float(v[i]) for k, v in p.items()},
            level_satisfied=int(result.level_satisfied[i]), executed=True, success=g.success,
            category=g.category, detail=g.detail, seconds=g.seconds,
            T_world_grasp=result.grasps[i].tolist(), firm=g.firm,
        )  # fmt: skip
        records.append(Record(scene, record))
    return records


@dataclass(frozen=True)
class Tally:
    feasible: int
    agree: int
    disagree: int
    excluded: int
    causes: Counter

    @property
    def share(self) -> float:
        """Agreeing share of the feasible grasps that are motion cases (nan: none)."""
        judged = self.agree + self.disagree
        return self.agree / judged if judged else float("nan")


def tally(records: list[Record]) -> Tally:
    feasible = [r for r in records if r.feasible]
    verdicts = [r.verdict for r in feasible]
    count = Counter(v for v, _ in verdicts)
    causes = Counter(c for v, c in verdicts if v == DISAGREE)
    return Tally(len(feasible), count[AGREE], count[DISAGREE], count[EXCLUDED], causes)


def print_tables(rules: Path, motion: str, rows: list[tuple[str, list[Record], float]]) -> None:
    print(f"\n{rules}, {motion} motion, feasible = every ranked criterion met (p' > 1/2)\n")
    print("| scene | executed | feasible | agree | disagree | not a motion case | run [s] |")
    print("|---|---|---|---|---|---|---|")
    for scene, records, seconds in rows:
        t = tally(records)
        print(
            f"| {scene} | {len(records)} | {t.feasible} | {t.agree} | {t.disagree} "
            f"| {t.excluded} | {seconds:.0f} |"
        )
    every = [r for _, records, _ in rows for r in records]
    t = tally(every)
    print(f"| all | {len(every)} | {t.feasible} | {t.agree} | {t.disagree} | {t.excluded} | |")
    print(f"\nagree: {t.agree} of {t.agree + t.disagree} = {t.share:.1%}")
    print("\ndisagreements by cause:")
    for cause, n in t.causes.most_common() or [("none", 0)]:
        print(f"  {n:3d}  {cause}")
    for r in every:
        if r.feasible and r.verdict[0] == DISAGREE:
            print(f"  - {_line(r)}")
    beside = [r for r in every if r.feasible and r.verdict[1] in (QUALITY, HAND_ON_APPROACH)]
    if beside:
        print("\ncounted as agreeing, not a success (the grasp's quality, the hand's approach):")
        for r in beside:
            print(f"  - {_line(r)}")
    infeasible = Counter(r.verdict[1] for r in every if not r.feasible)
    if infeasible:
        print("\nexecuted but not feasible (left out), by outcome:")
        for cause, n in infeasible.most_common():
            print(f"  {n:3d}  {cause}")


def _line(r: Record) -> str:
    """One grasp's line: scene, rank, category, detail and its lowest p'."""
    g = r.grasp
    name, low = min(g.probabilities.items(), key=lambda kv: kv[1])
    return f"{r.scene} #{g.rank}: {g.category}: {g.detail} (lowest p' {name} {low:.3f})"


def main() -> None:
    from _runs import add_run_arguments

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_run_arguments(parser, "rules/plan.grace")
    parser.add_argument("--motion", default="kinematic", help="the executor's: kinematic, tracked")
    parser.add_argument("--json", type=Path, help="write every executed grasp's record here")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_agreement_") as tmp:
        for scene in expand_scenes(args.scenes):
            start = time.perf_counter()
            records = run_scene(args.rules, scene, args.top, args.seed, Path(tmp), args.motion)
            seconds = time.perf_counter() - start
            rows.append((scene, records, seconds))
            t = tally(records)
            print(
                f"{scene}: {len(records)} executed, {t.feasible} feasible, {t.agree} agree, "
                f"{t.disagree} disagree in {seconds:.0f} s",
                flush=True,
            )
    print_tables(args.rules, args.motion, rows)
    if args.json:
        data = [
            {**asdict(r), "feasible": r.feasible, "verdict": r.verdict[0], "cause": r.verdict[1]}
            for _, records, _ in rows
            for r in records
        ]
        args.json.write_text(json.dumps({"rules": str(args.rules), "records": data}, indent=1))


if __name__ == "__main__":
    main()
