"""`stability.net`: a learned point-cloud stability classifier with shipped weights."""

from __future__ import annotations

from typing import TYPE_CHECKING, ClassVar

import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.hand import context_hand
from gracelang.criteria.logit_ops import logit_and
from gracelang.criteria.registry import register
from gracelang.criteria.stability.features import (
    as_trained,
    contact_gate,
    nearest_and_indices,
    object_pool,
)
from gracelang.criteria.stability.threads import one_thread
from gracelang.criteria.stability.weights import load_network
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

SELECT_CHUNK = 512  # grasps per selection: (chunk, pool) distances and indices fit in cache


@register("stability.net")
class NetStability(Criterion):
    """Learned stability: a PointNet-style network over object points in the grasp frame.

    The `points` cloud points nearest the closing region (a deterministic top-k from a seeded
    pool, `features.py`), in the grasp frame, with their normals, go through a shared MLP and a
    max-pool together with the gripper's control points (`model.py`); the logit is the network's
    output divided by `temperature`, and-ed with `features.contact_gate` (no object point near
    the closing region, no stable grasp: the network never saw such grasps). The shipped
    weights were trained on floating-hand close-and-shake trials by
    `gracelang.training` (docs/stability.md) with the Panda hand; another robot's grasps are
    judged as the Panda's with its fingertips where that robot's are (`features.as_trained`).
    Gradients w.r.t. the grasp flow through the selected points' coordinates (float32 inside).
    """

    params = builtin_params("stability.net")

    double: ClassVar[bool] = False  # float64 inside (for gradient checks); float32 is faster
    weights: ClassVar[str] = ""  # path of other weights (a subclass sets it); "": the shipped ones

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        require_grasps(T_world_grasp, self.name)
        s = self.settings
        model = load_network(self.weights, self.double)
        dtype = torch.float64 if self.double else torch.float32
        pool_p, pool_n = object_pool(context, s["points"], s["seed"], self.name)
        pool = torch.cat((pool_p, pool_n), 1).to(dtype)  # (M, 6) position, normal

        def evaluate(T_all: torch.Tensor) -> torch.Tensor:
            out = [T_all.new_zeros(0)]
            for T in T_all.split(SELECT_CHUNK):
                index, nearest = nearest_and_indices(T.detach().to(dtype), pool[:, :3], s["points"])
                net = model.forward_world(T, pool, index).double() / s["temperature"]
                out.append(logit_and(net, contact_gate(T, pool_p, nearest)))
            return torch.cat(out)

        return one_thread(evaluate, as_trained(T_world_grasp, context_hand(context)))
