"""Gradient ascent on the lower bound L in the tangent space of SE(3): g' = g · Exp(δ)."""

from __future__ import annotations

from collections.abc import Callable

import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.geometry import se3

Evaluate = Callable[[torch.Tensor], Evaluation]


def clip_norm(grad: torch.Tensor, max_norm: float) -> torch.Tensor:
    """Rows of `grad` (B, 6) scaled down to norm `max_norm` (0 = no clipping); NaN/inf → 0."""
    grad = torch.nan_to_num(grad, nan=0.0, posinf=0.0, neginf=0.0)
    if max_norm <= 0:
        return grad
    norm = grad.norm(dim=-1, keepdim=True)
    return grad * torch.clamp(max_norm / norm.clamp_min(1e-300), max=1.0)


def ascend(
    evaluate: Evaluate,
    T_world_grasp: torch.Tensor,
    steps: int,
    step_translation: float,
    step_rotation: float,
    grad_clip: float = 0.0,
) -> tuple[torch.Tensor, int]:
    """`steps` gradient steps on L for each grasp (B, 4, 4); returns the grasps and the count of
    grasps evaluated."""
    scale = torch.tensor([step_translation] * 3 + [step_rotation] * 3, dtype=torch.float64)
    grasps = T_world_grasp.detach()
    for _ in range(steps):
        delta = torch.zeros(len(grasps), 6, dtype=torch.float64, requires_grad=True)
        bound = evaluate(se3.perturb_at_zero(grasps, delta)).lower_bound
        (grad,) = torch.autograd.grad(bound.sum(), delta)
        grasps = se3.perturb(grasps, clip_norm(grad, grad_clip) * scale).detach()
    return grasps, steps * len(grasps)
