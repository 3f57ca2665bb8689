"""The finite-difference check of a criterion's gradient, written once for every backend.

A criterion's logits are a function of the grasps; the optimizer moves a grasp g as g·Exp(δ)
with δ = (v, ω) ∈ R⁶ in the body frame (`se3.perturb`), so the derivative that matters is
d logit / dδ at δ = 0. Autograd's is compared with central differences, whose error is O(ε²)
on a smooth function and O(1) across a kink or a threshold: callers choose grasps away from
those.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import torch

from gracelang.context import Context
from gracelang.criteria.base import Criterion
from gracelang.geometry.se3 import perturb

Contexts = Context | Callable[[], Context]  # one context for every evaluation, or a fresh one each
FLOOR = 1e-3  # a grasp's gradient scale is at least this share of the batch's largest


@dataclass(frozen=True)
class TangentGradients:
    """d logit / dδ at δ = 0, (B, 6) each, from autograd and from central differences."""

    autograd: torch.Tensor
    numeric: torch.Tensor

    @property
    def scale(self) -> float:
        """The gradient's scale: its largest component over the batch."""
        return float(self.numeric.abs().max()) if self.numeric.numel() else 0.0

    def grasp_scales(self) -> torch.Tensor:
        """(B,) each grasp's largest component, at least FLOOR · scale: a nearly flat grasp is
        compared at that floor, below which the differences' round-off is not negligible."""
        return self.numeric.abs().amax(1).clamp_min(FLOOR * self.scale)

    def assert_match(self, tolerance: float) -> None:
        """Every component within `tolerance` times its grasp's scale, and a gradient that is
        not zero (the check is not vacuous)."""
        assert self.scale > 0.0, "the finite differences are all zero: nothing was checked"
        scales = self.grasp_scales()
        error = (self.autograd - self.numeric).abs().amax(1) / scales  # (B,)
        bad = torch.nonzero(error > tolerance)[:, 0].tolist()
        lines = [
            f"grasp {b}: error {float(error[b]):.2e} of its scale {float(scales[b]):.3g}"
            f"\n  autograd {self.autograd[b].tolist()}\n  numeric  {self.numeric[b].tolist()}"
            for b in bad
        ]
        assert not bad, f"gradients differ by more than {tolerance:g}:\n" + "\n".join(lines)


def tangent_gradients(
    criterion: Criterion, T: torch.Tensor, context: Contexts, eps: float = 1e-6
) -> TangentGradients:
    """Autograd and central differences (step `eps` per component) of the logits at grasps T
    (B, 4, 4) w.r.t. δ in T·Exp(δ). `context` may be a function that makes a fresh context for
    each evaluation, so that no warm start carries over between them."""
    fresh = context if callable(context) else lambda: context
    B = len(T)
    delta = torch.zeros(B, 6, dtype=torch.float64, requires_grad=True)
    (grad,) = torch.autograd.grad(criterion.logits(perturb(T, delta), fresh()).sum(), delta)
    numeric = torch.zeros_like(grad)
    with torch.no_grad():
        for k in range(6):
            step = torch.zeros(B, 6, dtype=torch.float64)
            step[:, k] = eps
            up = criterion.logits(perturb(T, step), fresh())
            down = criterion.logits(perturb(T, -step), fresh())
            numeric[:, k] = (up - down) / (2 * eps)
    return TangentGradients(grad, numeric)


def assert_tangent_gradients(
    criterion: Criterion,
    T: torch.Tensor,
    context: Contexts,
    tolerance: float = 1e-4,
    eps: float = 1e-6,
) -> TangentGradients:
    """`tangent_gradients`, asserted to match (`TangentGradients.assert_match`)."""
    gradients = tangent_gradients(criterion, T, context, eps)
    gradients.assert_match(tolerance)
    return gradients
