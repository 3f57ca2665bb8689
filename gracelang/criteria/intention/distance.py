"""The region distances as a torch function: `region_kernel` forwards, its Jacobians backwards.

Autograd over the all-pairs tensors cost ~1 ms per grasp on a 4,000-point object; the kernel
computes the same three distances and their derivatives by the chain rule in one pass over the
points near each grasp (see `region_kernel`), and the backward pass is one contraction.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from gracelang.criteria.intention import region_kernel
from gracelang.criteria.intention.parts import PartPoints
from gracelang.geometry.gripper import HandBox


def kernel_box(region: HandBox) -> np.ndarray:
    """(2, 3) [m] a contact region as the kernel takes it: centre, half extents (grasp frame)."""
    return np.ascontiguousarray([region.center, region.half_extents], dtype=np.float64)


class _RegionDistances(torch.autograd.Function):
    @staticmethod
    def forward(
        ctx: Any,
        T_world_grasp: torch.Tensor,
        parts: PartPoints,
        tau: float,
        absent: float,
        box: np.ndarray,
    ) -> torch.Tensor:
        T = np.ascontiguousarray(T_world_grasp.detach().cpu().numpy(), dtype=np.float64)
        B = T.shape[0]
        out = np.full((B, 3), absent)
        want_grad = bool(T_world_grasp.requires_grad)
        jac = np.zeros((B, 3, 12) if want_grad else (1, 3, 12))
        if B and len(parts.points):
            arrays = (parts.points, parts.cells, parts.cell_group, parts.reps, parts.present)
            region_kernel.distances(T, arrays, box, tau, want_grad, out, jac)
        ctx.save_for_backward(torch.from_numpy(jac).to(T_world_grasp))
        return torch.from_numpy(out).to(T_world_grasp)

    @staticmethod
    def backward(ctx: Any, grad_out: torch.Tensor) -> tuple[torch.Tensor | None, ...]:
        (jac,) = ctx.saved_tensors  # (B, 3, 12)
        g = torch.einsum("bo,boi->bi", grad_out, jac)  # (B, 12)
        grad = grad_out.new_zeros(grad_out.shape[0], 4, 4)
        grad[:, :3, :3] = g[:, :9].reshape(-1, 3, 3)
        grad[:, :3, 3] = g[:, 9:]
        return grad, None, None, None, None


def region_distances(
    T_world_grasp: torch.Tensor, parts: PartPoints, tau: float, absent: float, region: HandBox
) -> torch.Tensor:
    """(B, 3) [m]: soft minimum over the preferred points, over the avoided points (`absent`
    for a group the object lacks) and hard minimum over all, differentiable in the grasps.

    Args:
        T_world_grasp: (B, 4, 4) grasp poses.
        parts: the object's grouped points (`parts.group_points`).
        tau: [m] temperature of the soft minima.
        absent: [m] the distance of a group with no points.
        region: the gripper's contact region (`GripperModel.finger_region`).
    """
    return _RegionDistances.apply(T_world_grasp, parts, tau, absent, kernel_box(region))
