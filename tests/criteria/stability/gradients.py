"""Gradient ascent on log p, shared by the tests of the two stability criteria."""

from __future__ import annotations

import torch

from gracelang.context import Context
from gracelang.criteria.base import Criterion
from gracelang.geometry.se3 import perturb


def ascend_log_p(
    criterion: Criterion, T: torch.Tensor, context: Context, steps: int, lr: float, rot_lr: float
) -> torch.Tensor:
    """Grasps after `steps` normalised gradient steps on log p in the tangent space."""
    for _ in range(steps):
        delta = torch.zeros(len(T), 6, dtype=torch.float64, requires_grad=True)
        log_p = torch.nn.functional.logsigmoid(criterion.logits(perturb(T, delta), context))
        (g,) = torch.autograd.grad(log_p.sum(), delta)
        step = torch.cat(
            (
                lr * g[:, :3] / g[:, :3].norm(dim=1, keepdim=True).clamp_min(1e-12),
                rot_lr * g[:, 3:] / g[:, 3:].norm(dim=1, keepdim=True).clamp_min(1e-12),
            ),
            1,
        )
        T = perturb(T, step).detach()
    return T
