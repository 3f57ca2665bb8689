"""Why the best grasp gives up a level: which higher criterion the grasps that meet it lose.

A hierarchy trades lower levels for higher ones. For each level the best grasp does not satisfy
(P_i <= 0.5), we look at the grasps the optimizer has already evaluated (its initial samples
and its final population; no new criteria calls, no simulation) that do satisfy it, and name
the criterion of a level the best grasp keeps that none of them keeps:

    level 3 (reachable) given up: among the 12 evaluated grasps that satisfy it, none keeps
    `clear` (best p 0.041)
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.optim.result import OptimizationResult


@dataclass(frozen=True)
class Tradeoff:
    level: int  # 1-based
    names: tuple[str, ...]  # the level's criteria
    reason: str  # why, as a sentence after "given up: "

    def __str__(self) -> str:
        return f"level {self.level} ({' and '.join(self.names)}) given up: {self.reason}"


def tradeoffs(result: OptimizationResult) -> list[Tradeoff]:
    """The levels the best grasp of `result` gives up, each with the criterion that blocked it."""
    if not len(result):
        return []
    final, initial = result.evaluation, result.initial
    pool = final.with_logits(torch.cat([initial.logits, final.logits]).detach())
    held = final.level_probabilities[0] > 0.5  # (N,) levels the best grasp keeps
    found = []
    for level in range(final.n_levels):
        if held[level]:
            continue
        names = tuple(
            c for c, lv in zip(final.criteria, final.level_of, strict=True) if lv == level
        )
        found.append(Tradeoff(level + 1, names, _reason(pool, held, level)))
    return found


def _reason(pool: Evaluation, held: torch.Tensor, level: int) -> str:
    p_level = pool.level_probabilities[:, level]  # (M,)
    meets = p_level > 0.5
    n = int(meets.sum())
    if n == 0:
        return f"no evaluated grasp satisfies it (best P {_p(float(p_level.max()))})"
    above = [
        k for k, lv in enumerate(pool.level_of) if lv < level and bool(held[lv])
    ]  # criteria of the levels above that the best grasp keeps
    p = pool.probability_matrix[meets][:, above]  # (n, A)
    best = p.max(dim=0).values if above else torch.zeros(0)
    never = [(pool.criteria[k], float(b)) for k, b in zip(above, best, strict=True) if b <= 0.5]
    among = f"among the {n} evaluated grasps that satisfy it" if n > 1 else "one grasp satisfies it"
    none = "none keeps" if n > 1 else "but does not keep"
    if never:
        kept = " or ".join(f"`{c}` (best p {_p(b)})" for c, b in never)
        return f"{among}, {none} {kept}"
    fails = (p <= 0.5).sum(dim=0)  # (A,) grasps failing each criterion
    keep_all = (p > 0.5).all(dim=1)  # (n,) these keep every level above as well
    if int(keep_all.sum()) > 0:
        met = pool.requirements_met[meets][keep_all]
        if pool.requirements and not bool(met.any()):
            first = int(torch.nonzero(meets)[int(torch.nonzero(keep_all)[0])])
            broken = " and ".join(f"`{r}`" for r in pool.unmet_requirements(first))
            return f"{among}, those that keep every level above break the requirement {broken}"
        return f"{among}, some keep every level above but have a lower utility"
    worst = ", ".join(
        f"`{pool.criteria[k]}` fails on {int(f)}"
        for k, f in sorted(zip(above, fails.tolist(), strict=True), key=lambda kf: -kf[1])
        if f > 0
    )
    return f"{among}, {none} every level above together ({worst})"


def _p(value: float) -> str:
    return f"{value:.2f}" if value >= 0.005 else "< 0.01"
