"""The Panda hand's contact region (the space between the finger pads) and distances to it."""

from __future__ import annotations

import torch

from gracelang.geometry.gripper import FINGER_LENGTH, FINGER_MOUNT, FINGER_WIDTH, MAX_OPENING

# The box swept by the finger pads when they close from fully open, in the grasp frame:
# +x closing, +z approach; it spans the finger length and contains the TCP.
REGION_CENTER = (0.0, 0.0, FINGER_MOUNT + FINGER_LENGTH / 2)  # (3,) [m]
REGION_HALF_EXTENTS = (MAX_OPENING / 2, FINGER_WIDTH / 2, FINGER_LENGTH / 2)  # (3,) [m]
_EPS = 1e-9  # [m] keeps the gradient of the outside distance finite on the box surface


def region_signed_distances(
    T_world_grasp: torch.Tensor, points_world: torch.Tensor
) -> torch.Tensor:
    """Signed distance (B, N) [m] from each grasp's contact box to each point.

    Positive outside the box (Euclidean distance to it), negative inside (minus the distance to
    the nearest face), so it keeps a gradient everywhere.

    Args:
        T_world_grasp: (B, 4, 4) grasp poses.
        points_world: (N, 3) [m] points.
    """
    R_world_grasp = T_world_grasp[:, :3, :3]  # (B, 3, 3)
    t_world_grasp = T_world_grasp[:, :3, 3]  # (B, 3)
    # p_grasp = R^T (p_world - t): row vectors, (B, N, 3)
    points_grasp = torch.einsum(
        "bnj,bjk->bnk", points_world[None] - t_world_grasp[:, None], R_world_grasp
    )
    center = points_grasp.new_tensor(REGION_CENTER)
    half = points_grasp.new_tensor(REGION_HALF_EXTENTS)
    q = (points_grasp - center).abs() - half  # (B, N, 3) [m]
    outside = torch.sqrt(torch.relu(q).square().sum(dim=-1) + _EPS**2) - _EPS  # (B, N)
    inside = torch.clamp(q.amax(dim=-1), max=0.0)  # (B, N)
    return outside + inside
