"""What a hierarchy says about a batch of grasps: U, L, probabilities, levels, ranks.

Thresholds: a criterion with threshold θ counts as met when its probability p > θ. Its margin
z - logit(θ) is > 0 exactly then, and p' = σ(z - logit θ) is 1/2 exactly at p = θ. A threshold
says when a criterion is met and nothing else: the levels satisfied, the rank and every "is it
met" test use p', while U and L are the expected rank of the backends' own p, the same whatever
the thresholds. Raising a threshold so changes which grasps satisfy a level and never the order
of two grasps by U. At θ = 1/2, p' = p. `probability_matrix` holds p' (what every "is it met"
test compares with 1/2), and `raw_probability_matrix` the backends' own p.

Requirements: criteria outside the ranking that a returned grasp must meet (p' > 1/2 on each).
A grasp that meets them keeps its U; one that fails any ranks below every grasp that meets
them, as if the requirements were a level 0 above priority 1 that is either held or not:

    U_req(g) = U(g) - 2^N [g fails a requirement]          (U ∈ [-2^N, -1], so below every
                                                            grasp that meets them)
    L_req(g) = L(g) + sum_r log p'_r(g)                    (smooth: pulls gradient steps towards
                                                            meeting them)

U_req has U's gradient wherever it is defined (the step is constant between the boundaries), so
gradient steps, which use L, are unaffected by the step; the selection by U prefers grasps that
meet the requirements over any that do not.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import torch
import torch.nn.functional as F

from gracelang.compiler import utility as maths
from gracelang.compiler.ir import DEFAULT_THRESHOLD


@dataclass(frozen=True)
class Evaluation:
    """Per-column logits (B, C + R) and everything derived from them, computed on demand.

    The columns are the C ranked `criteria` (level by level) and then the R `requirements`.
    `thresholds` holds one θ per column; empty means 0.5 for every one.
    """

    criteria: tuple[str, ...]
    logits: torch.Tensor  # (B, C + R) float64, the backends' logits
    level_of: tuple[int, ...]  # (C,) 0-based level of each ranked criterion
    n_levels: int
    weighting: str = "uniform"
    thresholds: tuple[float, ...] = ()  # (C + R) or ()
    requirements: tuple[str, ...] = ()  # (R,)

    def __post_init__(self) -> None:
        columns = len(self.criteria) + len(self.requirements)
        if self.logits.ndim != 2 or self.logits.shape[1] != columns:
            raise ValueError(
                f"logits must have shape (B, {columns}): the criteria {self.criteria} and the "
                f"requirements {self.requirements}; got {tuple(self.logits.shape)} "
                "(evaluation.with_logits keeps the columns of an evaluation)"
            )
        if self.thresholds and len(self.thresholds) != columns:
            raise ValueError(f"{len(self.thresholds)} thresholds for {columns} columns")
        if len(self.level_of) != len(self.criteria):
            raise ValueError(f"{len(self.level_of)} levels for {len(self.criteria)} criteria")

    def with_logits(self, logits: torch.Tensor) -> Evaluation:
        """The same hierarchy's evaluation of other logits (same columns)."""
        return replace(self, logits=logits)

    @cached_property
    def _level_index(self) -> torch.Tensor:
        return torch.tensor(self.level_of, dtype=torch.int64, device=self.logits.device)

    @cached_property
    def margins(self) -> torch.Tensor:
        """(B, C + R) z - logit θ: each column's logit relative to its threshold (> 0: met)."""
        if all(t == DEFAULT_THRESHOLD for t in self.thresholds):
            return self.logits
        return self.logits - maths.threshold_offsets(self.thresholds).to(self.logits.device)

    @cached_property
    def _ranked(self) -> torch.Tensor:
        """(B, C) the margins of the ranked criteria."""
        margins = self.margins
        return margins[:, : len(self.criteria)] if self.requirements else margins

    @cached_property
    def _required(self) -> torch.Tensor:
        """(B, R) the margins of the requirements."""
        return self.margins[:, len(self.criteria) :]

    @cached_property
    def log_level_probabilities(self) -> torch.Tensor:
        """(B, N) log P_i of the backends' p, shared by U and L (thresholds do not enter)."""
        ranked = self.logits[:, : len(self.criteria)] if self.requirements else self.logits
        return maths.level_log_probs(ranked, self._level_index, self.n_levels)

    @cached_property
    def _met_log_level_probabilities(self) -> torch.Tensor:
        """(B, N) log P'_i, the product of each level's p': > log 1/2 where the level holds."""
        if self.margins is self.logits:
            return self.log_level_probabilities
        return maths.level_log_probs(self._ranked, self._level_index, self.n_levels)

    @cached_property
    def requirement_log_probabilities(self) -> torch.Tensor:
        """(B, R) log p' of each requirement."""
        return F.logsigmoid(self._required.clamp(-maths.LOGIT_LIMIT, maths.LOGIT_LIMIT))

    @cached_property
    def requirement_matrix(self) -> torch.Tensor:
        """(B, R) p' of each requirement (1/2 at its threshold)."""
        return torch.sigmoid(self._required)

    @cached_property
    def raw_requirement_matrix(self) -> torch.Tensor:
        """(B, R) p of each requirement, as its backend gives it."""
        return torch.sigmoid(self.logits[:, len(self.criteria) :])

    @cached_property
    def requirement_met(self) -> torch.Tensor:
        """(B, R) bool: whether each grasp meets each requirement (p > θ)."""
        return self.requirement_matrix > 0.5

    @cached_property
    def requirements_met(self) -> torch.Tensor:
        """(B,) bool: whether each grasp meets every requirement (True when there are none)."""
        return self.requirement_met.all(dim=-1)

    @cached_property
    def utility(self) -> torch.Tensor:
        """(B,) U = -E[rank], in [-2^N, -1]; below -2^N for a grasp failing a requirement."""
        u = maths.utility_from_levels(self.log_level_probabilities)
        return (
            maths.gated_utility(u, self.requirements_met, self.n_levels) if self.requirements else u
        )

    @cached_property
    def lower_bound(self) -> torch.Tensor:
        """(B,) L <= log(U + 2^N) (without requirements); only for gradient steps."""
        bound = maths.lower_bound_from_levels(self.log_level_probabilities, self.weighting)
        if self.requirements:
            bound = bound + self.requirement_log_probabilities.sum(-1)
        return bound

    @cached_property
    def expected_rank(self) -> torch.Tensor:
        return -self.utility

    @cached_property
    def probability_matrix(self) -> torch.Tensor:
        """(B, C) p' of each ranked criterion: 1/2 at its threshold, so p' > 1/2 ⇔ met."""
        return torch.sigmoid(self._ranked)

    @cached_property
    def raw_probability_matrix(self) -> torch.Tensor:
        """(B, C) p of each ranked criterion, as its backend gives it."""
        if not self.requirements and self.margins is self.logits:
            return self.probability_matrix
        return torch.sigmoid(self.logits[:, : len(self.criteria)])

    @property
    def probabilities(self) -> dict[str, torch.Tensor]:
        """p' of each ranked criterion, by name."""
        return {name: self.probability_matrix[:, k] for k, name in enumerate(self.criteria)}

    @property
    def raw_probabilities(self) -> dict[str, torch.Tensor]:
        """p of each ranked criterion, by name."""
        return {name: self.raw_probability_matrix[:, k] for k, name in enumerate(self.criteria)}

    @property
    def requirement_probabilities(self) -> dict[str, torch.Tensor]:
        """p' of each requirement, by name."""
        return {name: self.requirement_matrix[:, k] for k, name in enumerate(self.requirements)}

    @cached_property
    def level_probabilities(self) -> torch.Tensor:
        """(B, N) P'_i = prod_j p'_ij: level i holds where P'_i > 1/2 (P_i without thresholds)."""
        return torch.exp(self._met_log_level_probabilities)

    @cached_property
    def level_satisfied(self) -> torch.Tensor:
        """(B,) how many levels from the top hold (P_i > 0.5) before the first that fails."""
        return maths.satisfied_levels(self.level_probabilities)

    @cached_property
    def rank(self) -> torch.Tensor:
        """(B,) the rank if each level holds exactly when P_i > 0.5; 2^N more for a grasp that
        fails a requirement."""
        rank = maths.hard_rank(self.level_probabilities)
        if self.requirements:
            rank = rank + 2.0**self.n_levels * (~self.requirements_met).to(rank.dtype)
        return rank

    def threshold_of(self, column: int) -> float:
        return self.thresholds[column] if self.thresholds else DEFAULT_THRESHOLD

    def probability_label(self, column: int) -> str:
        """A table's heading for ranked criterion `column`: p(name), and the bar it must pass
        where that is not 1/2 (p(clear)>0.95)."""
        threshold = self.threshold_of(column)
        bar = "" if threshold == DEFAULT_THRESHOLD else f">{threshold:g}"
        return f"p({self.criteria[column]}){bar}"

    def unmet_requirements(self, index: int) -> tuple[str, ...]:
        """The requirements grasp `index` fails, in order."""
        met = self.requirement_met[index]
        return tuple(
            name for name, ok in zip(self.requirements, met.tolist(), strict=True) if not ok
        )

    def _p_text(self, index: int, column: int, name: str) -> str:
        p_prime = torch.sigmoid(self.margins[index, column]).item()
        threshold = self.threshold_of(column)
        if threshold == DEFAULT_THRESHOLD:
            return f"p({name}) = {p_prime:.4g}"
        raw = torch.sigmoid(self.logits[index, column]).item()
        return f"p({name}) = {raw:.4g} vs θ {threshold:g} (p' = {p_prime:.4g})"

    def explain(self, index: int) -> str:
        """A per-level, per-criterion account of grasp `index`."""
        weights = maths.level_weights(self.n_levels)
        lines = [
            f"grasp {index}: U = {self.utility[index].item():.6g}, "
            f"L = {self.lower_bound[index].item():.6g}, "
            f"levels satisfied from the top: {int(self.level_satisfied[index])}"
        ]
        if self.requirements:
            unmet = self.unmet_requirements(index)
            verdict = "fails " + ", ".join(unmet) if unmet else "meets them"
            parts = ", ".join(
                self._p_text(index, len(self.criteria) + k, name)
                for k, name in enumerate(self.requirements)
            )
            lines.append(f"  requirements: {verdict}  [{parts}]")
        for level in range(self.n_levels):
            members = [k for k, lv in enumerate(self.level_of) if lv == level]
            p_level = self.level_probabilities[index, level].item()
            parts = ", ".join(self._p_text(index, k, self.criteria[k]) for k in members)
            lines.append(
                f"  level {level + 1} (weight {weights[level].item():g}): "
                f"P = {p_level:.4g}  [{parts}]"
            )
        return "\n".join(lines)
