"""Finite-difference and gradient-ascent checks shared by the two stability criteria."""

from __future__ import annotations

import torch

from gracelang.context import Context
from gracelang.criteria.base import Criterion
from gracelang.geometry.se3 import perturb


def tangent_gradients(
    criterion: Criterion, T: torch.Tensor, context: Context, eps: float = 1e-6
) -> tuple[torch.Tensor, torch.Tensor]:
    """(autograd, central finite differences) of the logits w.r.t. δ in g·Exp(δ), each (B, 6)."""
    delta = torch.zeros(len(T), 6, dtype=torch.float64, requires_grad=True)
    (grad,) = torch.autograd.grad(criterion.logits(perturb(T, delta), context).sum(), delta)
    fd = torch.zeros_like(grad)
    with torch.no_grad():
        for k in range(6):
            e = torch.zeros(len(T), 6, dtype=torch.float64)
            e[:, k] = eps
            up = criterion.logits(perturb(T, e), context)
            down = criterion.logits(perturb(T, -e), context)
            fd[:, k] = (up - down) / (2 * eps)
    return grad, fd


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
