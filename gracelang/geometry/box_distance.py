"""Signed distance from points to axis-aligned boxes: the one implementation that the collision
criteria (points to the gripper boxes) and the contact region (points to the space between the
fingers) both use.

    sd = ‖max(|u| - h, 0)‖ + min(max_i(|u_i| - h_i), 0)      (negative inside)

for a point u in the box's frame (centre at 0) and half extents h.
"""

from __future__ import annotations

from collections.abc import Sequence

import torch


def box_signed_distance(
    u: Sequence[torch.Tensor], half: Sequence[torch.Tensor | float]
) -> torch.Tensor:
    """Signed distance of local points, rows u_0, u_1, u_2 (any shape, broadcast together), to
    boxes of half extents h_0, h_1, h_2 (tensors of that shape, or floats).

    Struct-of-arrays layout (one contiguous row per coordinate): reductions over a trailing
    axis of size 3 are an order of magnitude slower in torch than three row operations.
    """
    q0, q1, q2 = (u[j].abs() - half[j] for j in range(3))
    o0, o1, o2 = q0.clamp(min=0.0), q1.clamp(min=0.0), q2.clamp(min=0.0)
    sq = o0 * o0 + o1 * o1 + o2 * o2
    # ‖outside‖ with a safe gradient at 0 (points inside the box or on a face plane)
    out_norm = torch.where(sq > 0, sq.clamp(min=1e-300).sqrt(), torch.zeros_like(sq))
    return out_norm + torch.maximum(torch.maximum(q0, q1), q2).clamp(max=0.0)
