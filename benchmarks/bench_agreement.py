"""Whether the criteria and the executor agree: the executed grasps that every criterion calls
feasible, and how many of them get a planned path and execute without a collision of the arm.

    python benchmarks/bench_agreement.py          # plan.grace on shelf, diner, box, bowl
    python benchmarks/bench_agreement.py --rules rules/sec.grace \
        --scenes gen-shelf:700-702 gen-table:700-702 gen-box:700-702 --json agreement.json

Each scene is one run of the main job (`gracec RULES --scene S --seed 0`, top 10 executed, no
pictures, one process). A grasp is *feasible* where every ranked criterion and every
requirement is met at the grasp the run executed (p' > 1/2: p above the criterion's
threshold, the run's own scores). Each feasible grasp's outcome is then one of (`classify`):

- **agree**: the executor found the arm, planned the way from home to the pre-grasp and went
  in without a collision: `success`, and a `grasp_failure` after the hand closed (dropped, not
  risen, still touching, not moved away). Those are failures of the grasp's quality, which
  `stability.net` judges, not of the motion.
- **disagree**: the motion failed, by cause: `robot_error` with no IK solution (for the
  pre-grasp, along the approach), no way to take the object away (the extraction's IK or room),
  home in collision or no collision-free path to the pre-grasp; `grasp_failure` with a
  collision at the pre-grasp or on the approach (split by whether only the hand and fingers hit,
  which `collision.boxes` judges, or a link of the arm, which `collision.robot` and
  `execution.plan` judge); `disturbed` (tracked motion: something knocked on the way in).
- **not a motion case**: `sim_error` (PyBullet failed) and anything not executed; left out.

Prints a table per scene, the share that agree, the disagreements grouped by cause and each
one with its detail and the lowest p' among its criteria; `--json OUT` writes every record.
"""

from __future__ import annotations

import argparse
import json
import re
import tempfile
import time
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path

AGREE, DISAGREE, EXCLUDED = "agree", "disagree", "not a motion case"
SCENES = ("shelf", "diner", "box", "bowl")
HAND_WORDS = ("hand", "finger", "gripper")  # a robot link with one of these in its name


@dataclass(frozen=True)
class Record:
    """One executed grasp: its run's scene, rank, outcome and the criteria's p' there."""

    scene: str
    rank: int
    category: str
    detail: str
    p: dict[str, float]  # p' of each ranked criterion and requirement (> 1/2: met)

    @property
    def feasible(self) -> bool:
        return all(v > 0.5 for v in self.p.values())

    @property
    def verdict(self) -> tuple[str, str]:
        return classify(self.category, self.detail)


def _hit_part(detail: str) -> str:
    """`hand` where every robot link named in a collision detail ("shelf (panda_link7,
    panda_hand)") is the hand or a finger, else `arm`."""
    found = re.search(r"\(([^()]*)\)\s*$", detail)
    links = [s.strip() for s in found.group(1).split(",")] if found else []
    if links and all(any(w in link for w in HAND_WORDS) for link in links):
        return "hand"
    return "arm"


def classify(category: str, detail: str) -> tuple[str, str]:
    """(verdict, cause) of one outcome: AGREE, DISAGREE or EXCLUDED (see the module doc), and
    the cause, e.g. "robot_error: no path to the pre-grasp" or "grasp_failure: collision on the
    approach (arm)"."""
    if category == "success":
        return AGREE, "success"
    if category == "grasp_failure":
        for where in ("at the pre-grasp", "on the approach"):
            if detail.startswith(f"collision {where}"):
                return DISAGREE, f"grasp_failure: collision {where} ({_hit_part(detail)})"
        return AGREE, "grasp_failure: grasp quality (after closing)"
    if category == "robot_error":
        if "no collision-free motion" in detail:
            return DISAGREE, "robot_error: no path to the pre-grasp"
        if detail.startswith("home collides"):
            return DISAGREE, "robot_error: home in collision"
        if "for the lift" in detail or "take the object away" in detail:
            return DISAGREE, "robot_error: no extraction"
        if "along the approach" in detail:
            return DISAGREE, "robot_error: no IK along the approach"
        if "no IK solution" in detail:
            return DISAGREE, "robot_error: no IK for the pre-grasp"
        return DISAGREE, f"robot_error: {detail}"
    if category == "disturbed":
        return DISAGREE, "disturbed: knocked on the way in"
    return EXCLUDED, category


def expand(names: list[str]) -> list[str]:
    """Scene names, with FAMILY:FIRST-LAST for a seed range of a generated family."""
    out = []
    for name in names:
        family, _, span = name.partition(":")
        if not span:
            out.append(name)
            continue
        first, _, last = span.partition("-")
        out += [f"{family}:{s}" for s in range(int(first), int(last or first) + 1)]
    return out


def run_scene(rules: Path, scene: str, top: int, seed: int, out: Path) -> list[Record]:
    """The records of one run of the main job on `scene` (its top `top` grasps executed)."""
    from gracelang.runner import RunRequest, run_job
    from gracelang.runner.display import Display

    request = RunRequest(
        rules, scene, overrides={"seed": seed}, top=top, out=out / scene.replace(":", "_"),
        render=False, workers=1,
    )  # fmt: skip
    outcome = run_job(request, Display(quiet=True))
    result = outcome.result
    if result is None or not outcome.report.executed:
        return []
    scored = result.evaluation
    names = list(scored.criteria) + list(scored.requirements)
    records = []
    for g in outcome.report.executed:
        i = g.rank - 1
        values = scored.probability_matrix[i].tolist() + scored.requirement_matrix[i].tolist()
        p = dict(zip(names, (float(v) for v in values), strict=True))
        records.append(Record(scene, g.rank, g.category, g.detail, p))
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


def print_tables(rules: Path, rows: list[tuple[str, list[Record], float]]) -> None:
    print(f"\n{rules}, feasible = every ranked criterion and requirement met (p' > 1/2)\n")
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
            name, low = min(r.p.items(), key=lambda kv: kv[1])
            print(f"  - {r.scene} #{r.rank}: {r.category}: {r.detail} (lowest p' {name} {low:.3f})")
    quality = [r for r in every if r.feasible and r.verdict[1].startswith("grasp_failure")]
    if quality:
        print("\ngrasp-quality failures (counted as agreeing):")
        for r in quality:
            print(f"  - {r.scene} #{r.rank}: {r.detail}")
    infeasible = Counter(r.verdict[1] for r in every if not r.feasible)
    if infeasible:
        print("\nexecuted but not feasible (not counted), by outcome:")
        for cause, n in infeasible.most_common():
            print(f"  {n:3d}  {cause}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", type=Path, default=Path("rules/plan.grace"))
    parser.add_argument("--scenes", nargs="+", default=list(SCENES))
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, help="write every executed grasp's record here")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory(prefix="bench_agreement_") as tmp:
        for scene in expand(args.scenes):
            start = time.perf_counter()
            records = run_scene(args.rules, scene, args.top, args.seed, Path(tmp))
            seconds = time.perf_counter() - start
            rows.append((scene, records, seconds))
            t = tally(records)
            print(
                f"{scene}: {len(records)} executed, {t.feasible} feasible, {t.agree} agree, "
                f"{t.disagree} disagree in {seconds:.0f} s",
                flush=True,
            )
    print_tables(args.rules, rows)
    if args.json:
        data = [
            {**asdict(r), "feasible": r.feasible, "verdict": r.verdict[0], "cause": r.verdict[1]}
            for _, records, _ in rows
            for r in records
        ]
        args.json.write_text(json.dumps({"rules": str(args.rules), "records": data}, indent=1))


if __name__ == "__main__":
    main()
