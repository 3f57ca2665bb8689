"""Grasp-level figures of a sweep: executed success, the agreement metric, why grasps fail.

**Agreement** asks whether the criteria's confidence is earned where the arm is concerned: of
the *executed* grasps whose criteria are all above 0.5 (every entry of
`GraspRecord.probabilities`), the fraction that the executor could not bring the arm to — a
**robot collision or no IK** (`ARM_FAILURES`, matched on the outcome's detail):

- `no IK`: "no IK solution for the pre-grasp / along the approach / for the lift";
- `pre-grasp collision`: "collision at the pre-grasp with ..." (the arm or hand, at the IK
  solution for the pre-grasp, inside the environment);
- `no free motion`: "no collision-free motion to the pre-grasp" (the planner found no path);
- `arm hit on the approach`: "collision on the approach with X (links)" where the links named
  include a link of the trial robot's arm (`robots.arm_links`: the Panda's `panda_link1` ..
  `panda_link8`, the UR5e's `shoulder_link` .. `tool0`);
- `other robot error`: any other `robot_error` outcome (kept, so that a new executor message
  of that category is still counted rather than lost).

A collision of the hand alone on the final approach (only the gripper's links named), a
drop or a short lift is not counted: that is the hand's path into the grasp, `collision.boxes`'
business. Approach collisions of confident grasps are shown beside the metric
(`Agreement.approach`), and every failure is in the failure breakdown.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import lru_cache

from gracelang.experiments.rowstats import ok_rows
from gracelang.experiments.trial import GraspRecord, TrialRow
from gracelang.robots import DEFAULT_ROBOT, arm_links, resolve_robot

CONFIDENT = 0.5  # every criterion above this: the hierarchy believes the grasp is feasible
ARM_FAILURES = (  # (kind, prefix of TrialOutcome.detail), see gracelang/sim/execute.py
    ("no IK", "no IK solution"),
    ("pre-grasp collision", "collision at the pre-grasp"),
    ("no free motion", "no collision-free motion"),
)
APPROACH = "collision on the approach"  # shown beside the metric; in it if an arm link hit
HIT_LINKS = re.compile(r"\(([^()]*)\)\s*$")  # "... with shelf (link_a, link_b)": the robot's links
OTHER_ROBOT_ERROR = "other robot error"
ARM_ON_APPROACH = "arm hit on the approach"
ROBOT_ERROR = "robot_error"  # gracelang.sim.outcome.ROBOT_ERROR (not imported: no simulator)


def family(scene: str) -> str:
    """`gen-shelf:103` -> `gen-shelf`; a built-in scene or a file is its own family."""
    head, sep, seed = scene.partition(":")
    return head if sep and seed.isdigit() else scene


@lru_cache(maxsize=16)
def _arm_links(robot: str) -> frozenset[str]:
    return frozenset(arm_links(resolve_robot(robot)))


def arm_failure(g: GraspRecord, robot: str = DEFAULT_ROBOT) -> str | None:
    """The kind of robot collision or missing IK that stopped an executed grasp of a trial with
    `robot` (a shipped name or a description file), or None."""
    if not g.executed or g.success:
        return None
    for kind, prefix in ARM_FAILURES:
        if g.detail.startswith(prefix):
            return kind
    hit = HIT_LINKS.search(g.detail) if g.detail.startswith(APPROACH) else None
    if hit and {name.strip() for name in hit.group(1).split(",")} & _arm_links(robot):
        return ARM_ON_APPROACH
    return OTHER_ROBOT_ERROR if g.category == ROBOT_ERROR else None


def confident(g: GraspRecord) -> bool:
    """Every criterion of the grasp above `CONFIDENT` (a grasp without criteria is not)."""
    return bool(g.probabilities) and all(p > CONFIDENT for p in g.probabilities.values())


def executed(rows: Iterable[TrialRow]) -> list[GraspRecord]:
    """The executed grasps of the trials that ran."""
    return [g for r in ok_rows(rows) for g in r.grasps if g.executed]


@dataclass(frozen=True)
class Agreement:
    """Executed grasps with all criteria above 0.5 (`confident`), and how many of them the
    arm could not reach (`arm_failed`, by kind), hit something on the approach (`approach`) or
    failed at all (`failed`)."""

    confident: int
    arm_failed: int
    failed: int
    approach: int = 0
    kinds: dict[str, int] = field(default_factory=dict)

    @property
    def rate(self) -> float | None:
        """The agreement metric: arm failures / confident executed grasps (None: none)."""
        return self.arm_failed / self.confident if self.confident else None


def agreement(rows: Iterable[TrialRow]) -> Agreement:
    sure = [(g, r.robot) for r in ok_rows(rows) for g in r.grasps if g.executed and confident(g)]
    failures = [arm_failure(g, robot) for g, robot in sure]
    kinds = Counter(k for k in failures if k is not None)
    failed = sum(not g.success for g, _ in sure)
    pairs = zip(sure, failures, strict=True)
    approach = sum(g.detail.startswith(APPROACH) and k is None for (g, _), k in pairs)
    return Agreement(len(sure), sum(kinds.values()), failed, approach, dict(kinds))


@dataclass(frozen=True)
class Success:
    """Successes among the executed grasps, and executed among the ranked top k."""

    successes: int
    executed: int
    slots: int  # top k of every trial that ran: the denominator of "successes / 10"
    firm: int = 0  # firm successes (gracelang.sim.grip)

    @property
    def rate(self) -> float | None:
        return self.successes / self.executed if self.executed else None

    def __str__(self) -> str:
        if not self.executed:
            return "–"
        return _fraction(self.successes, self.executed)

    def firm_text(self) -> str:
        """Firm successes over executed grasps, e.g. "2 / 7 (29 %)"."""
        return _fraction(self.firm, self.executed)


def _fraction(n: int, of: int) -> str:
    return f"{n} / {of} ({100 * n / of:.0f} %)" if of else "–"


def success(rows: Iterable[TrialRow]) -> Success:
    good = ok_rows(rows)
    done = [g for r in good for g in r.grasps if g.executed]
    firm = sum(g.firm for g in done)
    return Success(sum(g.success for g in done), len(done), sum(r.top for r in good), firm)


def failure_reason(detail: str) -> str:
    """A failure detail with its measured numbers blanked, so that equal causes count together
    ("the object rose only x cm during a 15 cm lift")."""
    return re.sub(r"\d+\.\d+", "x", detail)


def failures(rows: Iterable[TrialRow]) -> Counter[tuple[str, str]]:
    """(category, reason) of every ranked grasp that did not succeed, not-executed ones too."""
    return Counter(
        (g.category, failure_reason(g.detail))
        for r in ok_rows(rows)
        for g in r.grasps
        if not g.success
    )
