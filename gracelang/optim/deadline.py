"""Deadlines: GRaCE-OPT as an anytime optimizer.

With `deadline` [s] set, a method checks the clock between its rounds of work (the pool's
growth rounds, the outer iterations, the gradient steps) and stops before a round that would
end past the budget, returning the best grasps found so far. A round's cost is estimated from
the round before it (the first outer iteration from the first scoring's cost per grasp),
so that the answer comes at the budget, not one round after it. GRaCE-OPT's outer iterations
spend what is left on the best lineages: an iteration that cannot afford all R perturbs the
best r it can afford (`affordable`), so a short budget still refines the grasps that will be
returned first; where the budget cannot carry all R through the rest of the schedule, only the
best `top` are perturbed (`evolution._lineages`), and the pool grows only within a share of
the budget (`pool.GROWTH_SHARE`). Σ is annealed over the iterations the budget affords
(`rounds_after`), so the last of them refines with the finest Σ. The budget counts from the
call (or from `started`: the service counts from the request's arrival) and includes
sampling. A budget that does not even cover the first scoring is a `DeadlineError`: there is
no grasp to return. Without a deadline nothing is checked and the results are unchanged.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from gracelang.errors import GraceRuntimeError

# A first round's cost per grasp it makes, in first-scoring costs per grasp: the first outer
# iteration of handover.grace on the shelf (children perturbed, K = 2 gradient steps, IK from a
# fresh warm-start store, scored) took 2.2-3.4 times the first scoring's cost per child (median
# 2.8, seeds 0-9 on an idle machine)
FIRST_ROUND = 3.0
# The share of an outer iteration's cost that does not shrink with the lineages it perturbs
# (each evaluation's fixed work): handover.grace on the shelf took 0.07-0.09 s for 6 lineages
# and 0.16-0.20 s for 47-50, about 0.3-0.45 fixed; taken high so that a small last round
# does not overrun
FIXED_SHARE = 0.5
clock = time.perf_counter  # the deadline's clock [s]; every reading of it goes through here


class DeadlineError(GraceRuntimeError):
    """The budget ran out before the first scoring ended: no grasp to return."""

    def __init__(self, budget: float, needed: float, what: str) -> None:
        self.budget, self.needed = budget, needed
        super().__init__(
            f"the deadline of {budget:.3f} s is too short: {what} took {needed:.3f} s; "
            "allow more time (or fewer samples / a smaller pool)"
        )


@dataclass
class Deadline:
    """The clock of one optimization: `budget` [s] from `start` (a `clock()` reading), or none."""

    budget: float | None = None
    start: float = field(default_factory=lambda: clock())
    cut: bool = False  # a round of work was skipped for want of time
    first_cost: float = 0.0  # [s] per grasp, of the first scoring

    def now(self) -> float:
        return clock()

    def elapsed(self) -> float:
        return clock() - self.start

    def scored_first(self, count: int, began: float) -> None:
        """After the first scoring (of `count` grasps, begun at `began`, a `now()`): raise
        `DeadlineError` if it ended past the budget; remember its cost per grasp."""
        now = clock()
        self.first_cost = (now - began) / max(count, 1)
        if self.budget is not None and now - self.start > self.budget:
            what = f"sampling and the first scoring of {count} grasps"
            raise DeadlineError(self.budget, now - self.start, what)

    def round_cost(self, grasps: int) -> float:
        """[s] expected for a first round of work on `grasps` grasps (`FIRST_ROUND`)."""
        return FIRST_ROUND * self.first_cost * grasps

    def affordable(self, cost: Callable[[int], float], most: int) -> int:
        """The largest count up to `most` whose round, expected to take `cost(count)` [s] (not
        decreasing in count), ends within the budget (`most` without a deadline); fewer than
        `most` marks the run as cut."""
        if self.budget is None:
            return most
        left = self.budget - self.elapsed()
        low, high = 0, most  # cost(low) fits (or low = 0); find the last count that fits
        while low < high:
            mid = (low + high + 1) // 2
            low, high = (mid, high) if cost(mid) <= left else (low, mid - 1)
        self.cut = self.cut or low < most
        return low

    def rounds_after(self, this: float, each: float, most: int) -> int:
        """How many rounds of `each` [s] still end within the budget after one of `this` [s]
        that starts now, up to `most` (`most` without a deadline)."""
        if self.budget is None:
            return most
        left = self.budget - self.elapsed() - this
        if left <= 0:
            return 0
        return most if each <= 0 else min(most, int(left // each))

    def allows(self, cost: float, share: float = 1.0) -> bool:
        """Whether a round expected to take `cost` [s] ends within `share` of the budget; if
        not, the deadline is marked as having cut the run."""
        if self.budget is None or self.elapsed() + cost <= share * self.budget:
            return True
        self.cut = True
        return False


@dataclass
class RoundCost:
    """[s] a round of work on `count` units is expected to take: the last round's cost, of which
    FIXED_SHARE does not shrink with the count (before any round, a round of `most` units at
    `first_estimate` per unit, with the same fixed share)."""

    first_estimate: float  # [s] per unit of a whole round, before any round is seen
    most: int  # the units of a whole round
    last: tuple[int, float] | None = None  # (count, seconds) of the last round

    def observe(self, count: int, seconds: float) -> None:
        self.last = (count, seconds)

    def __call__(self, count: int) -> float:
        seen, seconds = self.last or (self.most, self.first_estimate * self.most)
        return seconds * (FIXED_SHARE + (1 - FIXED_SHARE) * count / seen)
