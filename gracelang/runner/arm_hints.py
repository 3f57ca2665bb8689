"""The arm configurations the criteria judged, handed to the executor as its first IK seeds.

`collision.robot` scores the arm at the pre-grasp configuration it found (the free one, where
its search found one). The simulated Panda has the same kinematics (pybullet_data's URDF and
example-robot-data's agree to 1e-7 m), so starting the executor's IK there makes it use the
arm the hierarchy scored whenever that arm is free in the simulator too: the criteria and the
executor agree by construction rather than by luck of the seeds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch

from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context

HintFn = Callable[[torch.Tensor], list[np.ndarray | None]]  # grasps (K, 4, 4) -> K hints


def pregrasp_hints(hierarchy: Hierarchy, context: Context) -> HintFn | None:
    """Hints from the hierarchy's first criterion that reports its pre-grasp configurations
    (`collision.robot`), or None when none does."""
    for backend in hierarchy.backends().values():
        configurations = getattr(backend, "pregrasp_configurations", None)
        if configurations is None:
            continue

        def hints(grasps: torch.Tensor, judged=configurations) -> list[np.ndarray | None]:
            q = judged(grasps, context)
            return [None] * len(grasps) if q is None else list(q)

        return hints
    return None
