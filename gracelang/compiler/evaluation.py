"""What a hierarchy says about a batch of grasps: U, L, probabilities, levels, ranks."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import torch

from gracelang.compiler import utility as maths


@dataclass(frozen=True)
class Evaluation:
    """Per-criterion logits (B, C) and everything derived from them, computed on demand."""

    criteria: tuple[str, ...]
    logits: torch.Tensor  # (B, C) float64
    level_of: tuple[int, ...]  # 0-based level of each criterion
    n_levels: int
    weighting: str = "uniform"

    @cached_property
    def _level_index(self) -> torch.Tensor:
        return torch.tensor(self.level_of, dtype=torch.int64, device=self.logits.device)

    @cached_property
    def log_level_probabilities(self) -> torch.Tensor:
        """(B, N) log P_i, shared by U and L."""
        return maths.level_log_probs(self.logits, self._level_index, self.n_levels)

    @cached_property
    def utility(self) -> torch.Tensor:
        """(B,) U = -E[rank], in [-2^N, -1]."""
        return maths.utility_from_levels(self.log_level_probabilities)

    @cached_property
    def lower_bound(self) -> torch.Tensor:
        """(B,) L <= log(U + 2^N); only for gradient steps, not rank preserving."""
        return maths.lower_bound_from_levels(self.log_level_probabilities, self.weighting)

    @cached_property
    def expected_rank(self) -> torch.Tensor:
        return -self.utility

    @cached_property
    def probability_matrix(self) -> torch.Tensor:
        """(B, C) p of each criterion."""
        return torch.sigmoid(self.logits)

    @property
    def probabilities(self) -> dict[str, torch.Tensor]:
        return {name: self.probability_matrix[:, k] for k, name in enumerate(self.criteria)}

    @cached_property
    def level_probabilities(self) -> torch.Tensor:
        """(B, N) P_i = prod_j p_ij."""
        return torch.exp(self.log_level_probabilities)

    @cached_property
    def level_satisfied(self) -> torch.Tensor:
        """(B,) how many levels from the top hold (P_i > 0.5) before the first that fails."""
        return maths.satisfied_levels(self.level_probabilities)

    @cached_property
    def rank(self) -> torch.Tensor:
        """(B,) the rank if each level holds exactly when P_i > 0.5."""
        return maths.hard_rank(self.level_probabilities)

    def explain(self, index: int) -> str:
        """A per-level, per-criterion account of grasp `index`."""
        weights = maths.level_weights(self.n_levels)
        lines = [
            f"grasp {index}: U = {self.utility[index].item():.6g}, "
            f"L = {self.lower_bound[index].item():.6g}, "
            f"levels satisfied from the top: {int(self.level_satisfied[index])}"
        ]
        for level in range(self.n_levels):
            members = [k for k, lv in enumerate(self.level_of) if lv == level]
            p_level = self.level_probabilities[index, level].item()
            parts = ", ".join(
                f"p({self.criteria[k]}) = {self.probability_matrix[index, k].item():.4g}"
                for k in members
            )
            lines.append(
                f"  level {level + 1} (weight {weights[level].item():g}): "
                f"P = {p_level:.4g}  [{parts}]"
            )
        return "\n".join(lines)
