"""The utility maths of the GRaCE method, batched in torch from criterion logits.

With N levels, level i (1 = most important) has weight w_i = 2^(N-i) and probability
P_i = prod_j p_ij, p = sigmoid(logit):

    U(g) = sum_i w_i P_i - 2^N                      (paper eq. 1), in [-2^N, -1]
    L(g) = C + (1/N) sum_i sum_j log p_ij,  C = log N + (1/N) sum_i log w_i

L is Jensen's bound on log(U + 2^N) = log sum_i (1/N)(N w_i P_i), so L <= log(U + 2^N).
The "rank" variant weights level i by alpha_i = w_i / W (W = 2^N - 1):
    L_rank(g) = log W + sum_i alpha_i log P_i <= log(U + 2^N).
Log-probabilities come from logsigmoid (never log(sigmoid)), so steep criteria keep gradients.
A threshold θ decides when a criterion is met (its logit against logit(θ), `threshold_offsets`)
and does not enter U or L; a grasp failing a requirement has 2^N taken off its U
(`gated_utility`).
Everything is float64: U must tell ranks apart exactly up to the deepest allowed hierarchy.
"""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

# Infinite logits (probability exactly 0 or 1) are legal; they are clamped to this magnitude so
# that U and L stay finite (the gradient there is zero either way).
LOGIT_LIMIT = 1e30


def level_weights(n_levels: int) -> torch.Tensor:
    """(N,) float64: 2^(N-1), ..., 2, 1."""
    return torch.pow(2.0, torch.arange(n_levels - 1, -1, -1, dtype=torch.float64))


def membership(level_of: torch.Tensor, n_levels: int) -> torch.Tensor:
    """(C, N) float64 with a 1 where criterion c belongs to level i."""
    matrix = torch.zeros(len(level_of), n_levels, dtype=torch.float64, device=level_of.device)
    matrix[torch.arange(len(level_of), device=level_of.device), level_of] = 1.0
    return matrix


def level_log_probs(logits: torch.Tensor, level_of: torch.Tensor, n_levels: int) -> torch.Tensor:
    """(B, N) log P_i from logits (B, C); `level_of` (C,) holds each criterion's 0-based level.

    Infinite logits are clamped to ±LOGIT_LIMIT first: exp(-1e30) is exactly 0, and the sum over
    a level stays free of inf - inf.
    """
    log_p = F.logsigmoid(logits.to(torch.float64).clamp(-LOGIT_LIMIT, LOGIT_LIMIT))
    return log_p @ membership(level_of, n_levels)


def utility_from_levels(log_levels: torch.Tensor) -> torch.Tensor:
    """(B,) U from (B, N) log P_i."""
    n_levels = log_levels.shape[-1]
    return torch.exp(log_levels) @ level_weights(n_levels) - 2.0**n_levels


def lower_bound_from_levels(log_levels: torch.Tensor, weighting: str = "uniform") -> torch.Tensor:
    """(B,) L from (B, N) log P_i; `weighting` is "uniform" (the paper) or "rank"."""
    n_levels = log_levels.shape[-1]
    weights = level_weights(n_levels)
    if weighting == "uniform":
        constant = math.log(n_levels) + torch.log(weights).mean()
        return constant + log_levels.sum(-1) / n_levels
    if weighting == "rank":
        total = weights.sum()
        return torch.log(total) + log_levels @ (weights / total)
    raise ValueError(f"weighting must be 'uniform' or 'rank', not {weighting!r}")


def threshold_offsets(thresholds: tuple[float, ...]) -> torch.Tensor:
    """(C,) float64 logit(θ) = log θ - log(1 - θ) of each threshold in (0, 1); 0 at θ = 1/2."""
    return torch.tensor(
        [0.0 if t == 0.5 else math.log(t) - math.log1p(-t) for t in thresholds],
        dtype=torch.float64,
    )


def gated_utility(utility: torch.Tensor, met: torch.Tensor, n_levels: int) -> torch.Tensor:
    """(B,) U of N levels, less 2^N where `met` (B,) is False: below every grasp that meets
    the requirements (U >= -2^N), in the same order among the grasps that fail them."""
    return utility - 2.0**n_levels * (~met).to(utility.dtype)


def utility(logits: torch.Tensor, level_of: torch.Tensor, n_levels: int) -> torch.Tensor:
    """(B,) U in [-2^N, -1]."""
    return utility_from_levels(level_log_probs(logits, level_of, n_levels))


def lower_bound(
    logits: torch.Tensor, level_of: torch.Tensor, n_levels: int, weighting: str = "uniform"
) -> torch.Tensor:
    """(B,) L, the Jensen lower bound of log(U + 2^N)."""
    return lower_bound_from_levels(level_log_probs(logits, level_of, n_levels), weighting)


def satisfied_levels(level_probs: torch.Tensor, threshold: float = 0.5) -> torch.Tensor:
    """(B,) int: how many levels from the top hold (P_i > threshold) before the first that fails."""
    holds = (level_probs > threshold).to(torch.int64)
    return torch.cumprod(holds, dim=-1).sum(-1)


def hard_rank(level_probs: torch.Tensor, threshold: float = 0.5) -> torch.Tensor:
    """(B,) the rank 2^N - sum_i 2^(N-i) [P_i > threshold]: 1 is best."""
    n_levels = level_probs.shape[-1]
    holds = (level_probs > threshold).to(torch.float64)
    return 2.0**n_levels - holds @ level_weights(n_levels)
