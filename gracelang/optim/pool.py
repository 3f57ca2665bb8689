"""The feasible pool: where GRaCE-OPT (and `es`) start when the feasible region is small.

Fifty samples of q0 may hold no grasp that satisfies the hierarchy (on the mug packed in the
`box` scene about one sample in thirty does), and children of infeasible parents rarely climb
into a region that small. So the method draws `pool` grasps with the same sampler, scores
them once in one batch, and starts its R = `samples` lineages from the best of them by U.
R stays what the paper means; the pool only chooses where the lineages begin.

The best R by U alone may sit on one spot (one feasible patch, a dozen near-copies of one
grasp). With `spacing` > 0 they are picked apart instead (`gracelang.optim.spacing`); when fewer
than R lie that far apart, the best of the rest fill the population.
"""

from __future__ import annotations

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.optim.evolution import Population
from gracelang.optim.spacing import spaced_best
from gracelang.optim.tangent import Evaluate


def start_from_pool(
    evaluate: Evaluate, pool: torch.Tensor, keep: int, spacing: float
) -> tuple[Population, Evaluation]:
    """Score `pool` (P, 4, 4) once; the population of its `keep` spaced best, and the pool's
    evaluation (what `OptimizationResult.initial` reports: the sampler's grasps)."""
    with torch.no_grad():
        scored = evaluate(pool)
    pick = spaced_best(pool, scored.utility, keep, spacing)
    return Population(pool[pick], scored.logits[pick], scored.utility[pick]), scored
