"""Operations on criterion logits shared by the families."""

from __future__ import annotations

import torch


def logit_and(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """logit(σ(a) σ(b)) = -logsumexp(-a, -b, -a-b), exact and stable for any a, b."""
    return -torch.logsumexp(torch.stack((-a, -b, -a - b)), 0)
