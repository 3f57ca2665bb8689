"""The feasible pool: where GRaCE-OPT (and `es`) start when the feasible region is small.

Fifty samples of q0 may hold no grasp that satisfies the hierarchy (a mug in a box: about one
sample in twenty-five does), and children of infeasible parents rarely climb into a region that
small. So the method draws `pool` grasps with the same sampler, scores them once in one batch,
and starts its R = `samples` lineages from the best of them by U. R stays what the paper means;
the pool only chooses where the lineages begin.

The best R by U alone may sit on one spot (one feasible patch, a dozen near-copies of one
grasp), and a population that starts on one spot ends on it: one lineage whose grasps all fail
together. `spaced_best` picks them greedily instead: in order of U, a grasp is taken only if it
lies at least `spacing` (`se3.distance`: ‖Δt‖ + 0.1 m/rad · ∠ΔR) from every grasp taken; when
fewer than R are that far apart, the best of the rest fill the population.
"""

from __future__ import annotations

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.geometry import se3
from gracelang.optim.evolution import Population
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


def spaced_best(
    T_world_grasp: torch.Tensor, utility: torch.Tensor, keep: int, spacing: float
) -> torch.Tensor:
    """Indices (≤ keep,) into the P grasps (P, 4, 4), in order of U: greedily the best that lie
    `spacing` [m] apart (`se3.distance`), then the best of the rest (see the module doc).

    The loop runs over the picks (at most `keep`), each a batched distance to all P grasps.
    """
    order = torch.sort(utility.detach(), descending=True, stable=True).indices
    if spacing <= 0 or len(order) <= keep:
        return order[:keep]
    ranked = T_world_grasp.detach()[order]
    nearest = torch.full((len(order),), torch.inf, dtype=ranked.dtype)  # to the nearest pick
    taken = torch.zeros(len(order), dtype=torch.bool)
    for _ in range(keep):
        free = torch.nonzero(~taken & (nearest >= spacing))
        if len(free) == 0:
            break
        first = int(free[0, 0])  # the best by U still far enough from every pick
        taken[first] = True
        nearest = torch.minimum(nearest, se3.distance(ranked[first].expand_as(ranked), ranked))
    rest = torch.nonzero(~taken)[: keep - int(taken.sum()), 0]
    taken[rest] = True
    return order[torch.nonzero(taken)[:, 0]]  # positions in `order` are ranks by U
