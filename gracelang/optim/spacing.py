"""Grasps picked apart: so that a population, or the top of a ranking, is not one spot.

The best grasps by U often sit within millimetres of each other (one feasible patch, the
children of one lineage), and near-copies fail together. In order of U, a grasp is picked only
if it lies at least `spacing` (`se3.distance`: ‖Δt‖ + 0.1 m/rad · ∠ΔR) from every grasp picked
before it. The loop runs over the picks, each a batched distance to all P grasps.
"""

from __future__ import annotations

import torch

from gracelang.geometry import se3


def spaced_best(
    T_world_grasp: torch.Tensor, utility: torch.Tensor, keep: int, spacing: float
) -> torch.Tensor:
    """Indices (≤ keep,) into the P grasps (P, 4, 4), in order of U: the greedy picks `spacing`
    [m] apart, and when fewer than `keep` lie that far apart, the best of the rest."""
    order = _by_utility(utility)
    if spacing <= 0 or len(order) <= keep:
        return order[:keep]
    taken = torch.zeros(len(order), dtype=torch.bool)
    taken[_picks(T_world_grasp.detach()[order], keep, spacing)] = True
    taken[torch.nonzero(~taken)[: keep - int(taken.sum()), 0]] = True
    return order[torch.nonzero(taken)[:, 0]]  # positions in `order` are ranks by U


def spaced_order(
    T_world_grasp: torch.Tensor, utility: torch.Tensor, spacing: float
) -> torch.Tensor:
    """A permutation of the P grasps: the greedy picks `spacing` [m] apart in order of U, then
    the rest in order of U (spacing 0: sorted by U, ties in the given order)."""
    order = _by_utility(utility)
    if spacing <= 0:
        return order
    picks = _picks(T_world_grasp.detach()[order], len(order), spacing)
    rest = torch.ones(len(order), dtype=torch.bool)
    rest[picks] = False
    return order[torch.cat([picks, torch.nonzero(rest)[:, 0]])]


def _by_utility(utility: torch.Tensor) -> torch.Tensor:
    return torch.sort(utility.detach(), descending=True, stable=True).indices


def _picks(ranked: torch.Tensor, keep: int, spacing: float) -> torch.Tensor:
    """Positions (≤ keep,) into `ranked` (P, 4, 4), best first, of the greedy spaced picks."""
    nearest = torch.full((len(ranked),), torch.inf, dtype=ranked.dtype)  # to the nearest pick
    picks: list[int] = []
    while len(picks) < keep:
        free = torch.nonzero(nearest >= spacing)  # a pick is at distance 0 from itself
        if len(free) == 0:
            break
        picks.append(int(free[0, 0]))  # the best by U still far enough from every pick
        nearest = torch.minimum(nearest, se3.distance(ranked[picks[-1]].expand_as(ranked), ranked))
    return torch.tensor(picks, dtype=torch.long)
