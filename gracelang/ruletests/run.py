"""Running rule-file test cases: each (case, seed) is one run of the main job, checked against the
case's expectations; the runs go to worker processes so that a suite takes its slowest cases'
time, not their sum."""

from __future__ import annotations

import multiprocessing
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from gracelang.ruletests.spec import RuleCase


@dataclass(frozen=True)
class CaseOutcome:
    """One run of a case: what happened and which expectations failed (empty: passed)."""

    case: RuleCase
    seed: int
    failures: tuple[str, ...]
    summary: str  # what the run gave, in a few words
    seconds: float
    error: str | None = None  # the run itself raised (a broken rules file, a bad scene)

    @property
    def passed(self) -> bool:
        return not self.failures and self.error is None


@dataclass
class Suite:
    outcomes: list[CaseOutcome] = field(default_factory=list)

    @property
    def failed(self) -> list[CaseOutcome]:
        return [o for o in self.outcomes if not o.passed]


def run_case(case: RuleCase, seed: int) -> CaseOutcome:
    """Run the case once with `seed`; never raises (an error is the outcome's `error`)."""
    start = time.perf_counter()
    try:
        failures, summary = _run(case, seed)
    except Exception as e:  # a broken case must not take the suite down
        return CaseOutcome(
            case, seed, (), "", time.perf_counter() - start, f"{type(e).__name__}: {e}"
        )
    return CaseOutcome(case, seed, tuple(failures), summary, time.perf_counter() - start)


def _run(case: RuleCase, seed: int) -> tuple[list[str], str]:
    from gracelang import shipped_rules
    from gracelang.criteria.hand import context_hand
    from gracelang.criteria.intention import grasped_part
    from gracelang.runner import Display, RunRequest, run_job

    with tempfile.TemporaryDirectory(prefix="gracec-test-") as out:
        request = RunRequest(
            rules=Path(shipped_rules.resolve(case.rules)),
            scene=case.scene,
            target=case.object,
            say=case.say,
            overrides={**case.optimize, "seed": seed},
            top=case.top,
            execute=case.execute,
            out=Path(out) / "run",
            render=False,
        )
        outcome = run_job(request, Display(quiet=True))
    report, result, expect = outcome.report, outcome.result, case.expect
    n = min(case.top, len(result)) if result is not None else 0
    level = int(result.level_satisfied[0]) if result is not None and n else 0
    parts: list[str | None] = []
    seen = outcome.perceived
    if result is not None and n and seen is not None and seen.context.object is not None:
        cloud = seen.context.object
        if cloud.part_labels is not None and cloud.part_names:
            region = context_hand(seen.context).finger_region()
            parts = grasped_part(result.grasps[:n], cloud, region=region)
    failures = []
    if expect.no_grasp is not None and (report.outcome == "no_grasp") != expect.no_grasp:
        said = report.no_grasp_reason or f"{report.outcome}"
        failures.append(f"no_grasp = {expect.no_grasp}, got {said}")
    if expect.min_successes is not None and report.successes < expect.min_successes:
        failures.append(
            f"≥ {expect.min_successes} successes, got {report.successes} of {len(report.executed)}"
        )
    if expect.level is not None and level < expect.level:
        failures.append(f"level ≥ {expect.level}, the best grasp holds {level}")
    if expect.part is not None:
        best = parts[0] if parts else None
        share = sum(p == expect.part for p in parts) / n if n else 0.0
        if best != expect.part:
            failures.append(f"the best grasp on '{expect.part}', got {best or 'no part'}")
        elif share < expect.part_share:
            failures.append(
                f"≥ {expect.part_share:.0%} of the top {n} on '{expect.part}', got {share:.0%}"
            )
    summary = f"level {level}, " + (
        f"{report.successes}/{len(report.executed)} succeeded ({report.firm_successes} firm)"
        if report.executed
        else report.outcome
    )
    if parts:
        summary += f", best on {parts[0] or 'no part'}"
    return failures, summary


def run_suite(
    cases: Sequence[RuleCase],
    workers: int = 1,
    on_done: Callable[[int, int, CaseOutcome], None] | None = None,
) -> Suite:
    """Every (case, seed), on `workers` processes (1: here); `on_done(n, total, outcome)`."""
    jobs = [(case, seed) for case in cases for seed in case.seeds]
    suite = Suite()
    for n, outcome in enumerate(_outcomes(jobs, workers), start=1):
        suite.outcomes.append(outcome)
        if on_done is not None:
            on_done(n, len(jobs), outcome)
    return suite


def _outcomes(jobs: list[tuple[RuleCase, int]], workers: int) -> Iterator[CaseOutcome]:
    if workers <= 1 or len(jobs) <= 1:
        yield from (run_case(case, seed) for case, seed in jobs)
        return
    context = multiprocessing.get_context("spawn")  # PyBullet and torch threads do not fork
    with ProcessPoolExecutor(min(workers, len(jobs)), mp_context=context) as pool:
        yield from pool.map(_run_job, jobs)


def _run_job(job: tuple[RuleCase, int]) -> CaseOutcome:
    import torch

    torch.set_num_threads(1)  # N workers on N cores, not N²
    return run_case(*job)
