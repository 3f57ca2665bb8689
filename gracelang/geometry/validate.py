"""Checks on grasp batches shared by the criteria: shape, dtype, finiteness, rigidity."""

from __future__ import annotations

import weakref

import torch

from gracelang.errors import BackendError
from gracelang.geometry.se3 import rigidity_error

RIGID_TOLERANCE = 1e-5  # max |RᵀR - I| etc. accepted as a rigid transform


def require_grasps(T_world_grasp: torch.Tensor, backend: str) -> None:
    """Raise BackendError unless T_world_grasp is a (B, 4, 4) float64 batch of rigid transforms.

    Optimisers build grasps as g · Exp(δ), which stays rigid to ~1e-12; anything further off is a
    caller's bug (a scaled matrix, NaN from upstream) and must not turn into NaN gradients here.
    """
    if not isinstance(T_world_grasp, torch.Tensor):
        raise BackendError(backend, f"grasps must be a torch.Tensor, got {type(T_world_grasp)}")
    if T_world_grasp.ndim != 3 or T_world_grasp.shape[1:] != (4, 4):
        raise BackendError(
            backend, f"grasps must have shape (B, 4, 4), got {tuple(T_world_grasp.shape)}"
        )
    if T_world_grasp.dtype != torch.float64:
        raise BackendError(backend, f"grasps must be float64, got {T_world_grasp.dtype}")
    if T_world_grasp.shape[0] == 0 or _checked_before(T_world_grasp):
        return
    err = rigidity_error(T_world_grasp.detach())
    bad = torch.nonzero(~(err <= RIGID_TOLERANCE))[:, 0]
    if bad.numel():
        raise BackendError(
            backend,
            f"{bad.numel()} of {len(err)} grasps are not rigid transforms (first: index "
            f"{int(bad[0])}, error {float(err[bad[0]]):.3g}); re-orthonormalise or drop them",
        )
    _last_checked[:] = [weakref.ref(T_world_grasp), T_world_grasp._version]


_last_checked: list = [None, -1]  # the batch that passed last, and its version counter


def _checked_before(T: torch.Tensor) -> bool:
    """True if T is the very batch (same object, not modified since) that passed last: a
    hierarchy hands one batch to each of its criteria, which need not check it again."""
    ref, version = _last_checked
    return ref is not None and ref() is T and T._version == version
