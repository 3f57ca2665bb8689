"""Network inputs for a whole dataset, computed once: selected points per grasp, grasp frame.

The same `features` code as the criterion at run time, so training sees exactly what the
criterion will feed the network.
"""

from __future__ import annotations

import numpy as np
import torch

from gracelang.criteria.stability.features import (
    POOL_FACTOR,
    REGION_CENTER,
    object_pool,
    select_in_grasp_frame,
)
from gracelang.training.dataset import StabilityData


def dataset_inputs(
    data: StabilityData,
    points: int,
    seed: int,
    pool_fraction: float = 1.0,
    centre: torch.Tensor = REGION_CENTER,
) -> tuple[torch.Tensor, torch.Tensor]:
    """(G, k, 3) points and (G, k, 3) normals, float32, for every grasp of `data`, selected
    around the closing region's centre `centre` (3,) of the gripper that labelled them.

    `pool_fraction` < 1 keeps only that share of each cloud first (a sparser cloud, so the same
    number of nearest points covers more of the object): a density augmentation.
    """
    G = len(data.labels)
    out_p = torch.zeros(G, points, 3)
    out_n = torch.zeros(G, points, 3)
    rng = np.random.default_rng(seed)
    for i in range(len(data.kinds)):  # loop over objects; the grasps of each go as one batch
        g = data.grasps_of(i)
        if len(g) == 0:
            continue
        keep = max(points, int(pool_fraction * len(data.points[i])))
        rows = np.sort(rng.permutation(len(data.points[i]))[:keep])
        sub = StabilityData(
            data.kinds[i : i + 1],
            data.points[i : i + 1, rows],
            data.normals[i : i + 1, rows],
            data.T_object_grasp[:0],
            data.labels[:0],
            data.instance[:0],
        )
        pool_p, pool_n = object_pool(sub.context(0), points, seed, "training")
        T = torch.from_numpy(np.asarray(data.T_object_grasp[g], dtype=np.float64))
        with torch.no_grad():
            p, n = select_in_grasp_frame(T, pool_p, pool_n, points, centre)
        out_p[g, : p.shape[1]] = p.float()
        out_n[g, : n.shape[1]] = n.float()
    return out_p, out_n


__all__ = ["POOL_FACTOR", "dataset_inputs"]
