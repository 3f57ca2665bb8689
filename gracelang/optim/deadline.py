"""Deadlines: GRaCE-OPT as an anytime optimizer.

With `deadline` [s] set, a method checks the clock between its rounds of work (the pool's
growth rounds, the outer iterations, the gradient steps) and stops before a round that would
end past the budget, returning the best grasps found so far. A round's cost is estimated from
the round before it (the first outer iteration from the first scoring's cost per grasp),
so that the answer comes at the budget, not one round after it. The budget counts from the
call (or from `started`: the service counts from the request's arrival) and includes
sampling. A budget that does not even cover the first scoring is a `DeadlineError`: there is
no grasp to return. Without a deadline nothing is checked and the results are unchanged.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from gracelang.errors import GraceRuntimeError

# A first round's cost per grasp it makes, in first-scoring costs per grasp: an outer iteration
# of handover.grace on the shelf (children perturbed, K = 2 gradient steps, IK from a fresh
# warm-start store, scored) took 2.6-3.9 times the first scoring's cost per child
FIRST_ROUND = 4.0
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

    def allows(self, cost: float) -> bool:
        """Whether a round expected to take `cost` [s] ends within the budget; if not, the
        deadline is marked as having cut the run."""
        if self.budget is None or self.elapsed() + cost <= self.budget:
            return True
        self.cut = True
        return False
