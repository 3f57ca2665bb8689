"""Run a criterion's forward and backward passes on one torch thread.

The stability criteria work on many small slices (a few hundred kB each). On the shared 2-core
machine, one thread measured 2 to 20 times faster on such ops than two: waking the second
thread costs more than the op, and far more when other processes hold the cores. Torch's thread
count is process-wide, so it is set to 1 only for the duration of the forward pass and of the
backward pass, then restored. The backward pass runs inside `torch.autograd.grad` on the graph
kept from the forward pass (as activation checkpointing does), so only first derivatives are
available: GRaCE-OPT's gradient steps need no more.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import torch

from gracelang.threads import single_thread


class _OneThread(torch.autograd.Function):
    """y = fn(x), with the forward and the backward pass each run on one thread."""

    @staticmethod
    def forward(ctx: Any, x: torch.Tensor, fn: Callable[[torch.Tensor], torch.Tensor]):
        with torch.enable_grad(), single_thread():
            x_inner = x.detach().requires_grad_(True)
            y = fn(x_inner)
        ctx.x_inner, ctx.y = x_inner, y
        return y.detach()

    @staticmethod
    def backward(ctx: Any, grad_y: torch.Tensor):
        with single_thread():
            (grad_x,) = torch.autograd.grad(ctx.y, ctx.x_inner, grad_y, allow_unused=True)
        ctx.x_inner = ctx.y = None  # free the graph
        return grad_x, None


def one_thread(fn: Callable[[torch.Tensor], torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    """fn(x) computed on one thread; differentiable (first order) when x requires grad."""
    if torch.get_num_threads() == 1:  # already (e.g. inside `optimize`): nothing to switch
        return fn(x)
    if torch.is_grad_enabled() and x.requires_grad:
        return _OneThread.apply(x, fn)
    with single_thread():
        return fn(x)
