"""The feasible pool: where GRaCE-OPT (and `es`) start when the feasible region is small.

Fifty samples of q0 may hold no grasp that satisfies the hierarchy (on the mug packed in the
`box` scene about one sample in thirty does), and children of infeasible parents rarely climb
into a region that small. So the method draws `pool` grasps with the same sampler, scores
them once in one batch, and starts its R = `samples` lineages from the best of them by U.
R stays what the paper means; the pool only chooses where the lineages begin.

Where the feasible region is smaller still, `pool` draws may hold no feasible grasp at all (a
mug behind a bottle in a box, a forearm under a board): none above 0.5 on every constraint, the
criteria of every family but `intention`. Then the pool grows, doubling, until it holds `top`
feasible grasps or reaches `pool_max`: scenes that need it pay for it, the others draw `pool` and
no more. The task preferences (`intention.*`: a handle, a handover region) are left out of that
test: raw samples rarely meet them, and they are what the optimizer climbs towards from any
feasible start (on the shelf, not one of 1,600 draws satisfies handover.grace's last level).
Every grasp drawn counts in the evaluations and in `sampling`.

The best R by U alone may sit on one spot (one feasible patch, a dozen near-copies of one
grasp). With `spacing` > 0 they are picked apart instead (`gracelang.optim.spacing`); when fewer
than R lie that far apart, the best of the rest fill the population.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.optim.deadline import Deadline
from gracelang.optim.evolution import Population
from gracelang.optim.spacing import spaced_best
from gracelang.optim.tangent import Evaluate
from gracelang.sampling.base import SamplingError


def start_from_pool(
    evaluate: Evaluate,
    pool: torch.Tensor,
    keep: int,
    spacing: float,
    grow: PoolGrowth | None = None,
    deadline: Deadline | None = None,
) -> tuple[Population, Evaluation, torch.Tensor]:
    """Score `pool` (P, 4, 4) once (and what `grow` adds to it); the population of its `keep`
    spaced best, the pool's evaluation and the pool (what `OptimizationResult.initial` and
    `initial_grasps` report: the sampler's grasps, all of them). With a `deadline`, the pool
    grows only by rounds expected to end within it (`optim.deadline`)."""
    clock = deadline or Deadline()
    began = clock.now()
    with torch.no_grad():
        scored = evaluate(pool)
    clock.scored_first(len(pool), began)
    round_ = 0
    while grow is not None and len(pool) < grow.limit and grow.feasible(scored) < grow.enough:
        count = min(len(pool), grow.limit - len(pool))
        if not clock.allows(_growth_cost(clock, count), share=GROWTH_SHARE):
            break
        round_ += 1
        try:
            more = grow.draw(count, round_)
        except SamplingError:  # q0 found nothing more: start from what there is
            break
        with torch.no_grad():
            logits = torch.cat((scored.logits, evaluate(more).logits))
        pool, scored = torch.cat((pool, more)), replace(scored, logits=logits)
    pick = spaced_best(pool, scored.utility, keep, spacing)
    return Population(pool[pick], scored.logits[pick], scored.utility[pick]), scored, pool


def _growth_cost(deadline: Deadline, count: int) -> float:
    """[s] to draw and score `count` more grasps, at the first scoring's cost per grasp
    (drawing costs about as much again)."""
    return 2.0 * deadline.first_cost * count


# The share of a deadline's budget by whose end growth rounds must end: the rest is left to the
# outer iterations, which refine the grasps the growth finds
GROWTH_SHARE = 0.5
PREFERENCES = ("intention",)  # criterion families the growth test leaves out (module doc)


@dataclass(frozen=True)
class PoolGrowth:
    """Draw more while fewer than `enough` grasps of the pool are feasible (p > 0.5 on every
    criterion column of `constraints`), doubling the pool each round, up to `limit` grasps:
    `draw(count, round)` gives more grasps from q0."""

    draw: Callable[[int, int], torch.Tensor]
    enough: int
    limit: int
    constraints: tuple[int, ...]

    def feasible(self, scored: Evaluation) -> int:
        """Grasps above their thresholds on every constraint and meeting every requirement."""
        p = scored.probability_matrix[:, list(self.constraints)]
        return int(((p > 0.5).all(dim=1) & scored.requirements_met).sum())


def constraint_columns(backends: Sequence[str]) -> tuple[int, ...]:
    """The columns of the criteria (by backend name, in criteria order) that are constraints:
    every family but the `PREFERENCES`."""
    return tuple(k for k, b in enumerate(backends) if b.split(".")[0] not in PREFERENCES)
