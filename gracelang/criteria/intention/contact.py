"""A gripper's contact region (the space between the finger pads) and distances to it: the
context robot's (`GripperModel.finger_region`), the default robot's when none is given."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from gracelang.geometry.box_distance import box_signed_distance
from gracelang.geometry.gripper import HandBox, finger_region

if TYPE_CHECKING:
    from gracelang.context import ObjectCloud

# The default robot's box swept by the fingers when they close from fully open, in the grasp
# frame (+x closing, +z approach); it spans the finger length and contains the TCP.
REGION = finger_region()


def region_signed_distances(
    T_world_grasp: torch.Tensor, points_world: torch.Tensor, region: HandBox = REGION
) -> torch.Tensor:
    """Signed distance (B, N) [m] from each grasp's contact box to each point.

    Positive outside the box (Euclidean distance to it), negative inside (minus the distance to
    the nearest face), so it keeps a gradient everywhere.

    Args:
        T_world_grasp: (B, 4, 4) grasp poses.
        points_world: (N, 3) [m] points.
        region: the contact box (grasp frame).
    """
    R_world_grasp = T_world_grasp[:, :3, :3]  # (B, 3, 3)
    t_world_grasp = T_world_grasp[:, :3, 3]  # (B, 3)
    # p_grasp = R^T (p_world - t): row vectors, (B, N, 3)
    points_grasp = torch.einsum(
        "bnj,bjk->bnk", points_world[None] - t_world_grasp[:, None], R_world_grasp
    )
    u = (points_grasp - points_grasp.new_tensor(region.center)).unbind(-1)  # 3 × (B, N) [m]
    return box_signed_distance(u, region.half_extents.tolist())


def grasped_part_counts(
    T_world_grasp: torch.Tensor | np.ndarray,
    cloud: ObjectCloud,
    margin: float = 0.0,
    region: HandBox = REGION,
) -> np.ndarray:
    """How many points of each part (B, K) lie inside each grasp's contact region.

    A point counts when its signed distance to the region is at most `margin` [m] (0: inside
    the box between the finger pads). Columns follow `cloud.part_names`.

    Args:
        T_world_grasp: (B, 4, 4) grasp poses in the world frame.
        cloud: the object cloud, with part labels.
        margin: [m] grow the region by this much (negative: shrink it).
        region: the gripper's contact box (grasp frame), the default robot's if not given.
    """
    if cloud.part_labels is None or not cloud.part_names:
        raise ValueError("the cloud has no part labels (part_labels and part_names)")
    T = torch.as_tensor(np.asarray(T_world_grasp, dtype=np.float64)).reshape(-1, 4, 4)
    points = torch.as_tensor(np.asarray(cloud.points, dtype=np.float64))  # (N, 3) [m]
    with torch.no_grad():
        inside = (region_signed_distances(T, points, region) <= margin).numpy()  # (B, N)
    one_hot = np.eye(len(cloud.part_names), dtype=np.int64)[np.asarray(cloud.part_labels)]
    return inside.astype(np.int64) @ one_hot  # (B, K)


def grasped_part(
    T_world_grasp: torch.Tensor | np.ndarray,
    cloud: ObjectCloud,
    margin: float = 0.0,
    region: HandBox = REGION,
) -> list[str | None]:
    """The part each grasp holds: the most frequent label between its finger pads, or None.

    This measures where a grasp lies (for tests, benchmarks and reports); it is not a criterion.
    A grasp whose region encloses no object point (it hovers beside the object) gets None.
    Ties go to the part listed first in `cloud.part_names`.
    """
    counts = grasped_part_counts(T_world_grasp, cloud, margin, region)  # (B, K)
    best = counts.argmax(axis=1)
    return [cloud.part_names[k] if counts[i, k] > 0 else None for i, k in enumerate(best.tolist())]
