"""`intention.region`: the grasp's contact region on the parts that suit the task."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.hand import context_hand
from gracelang.criteria.intention.distance import region_distances
from gracelang.criteria.intention.parts import PartPoints, group_points
from gracelang.criteria.intention.table import TaskRow, TaskTable, task_table
from gracelang.criteria.registry import register
from gracelang.errors import BackendError

if TYPE_CHECKING:
    from gracelang.context import Context, ObjectCloud

AUTO = "auto"


@dataclass(frozen=True)
class RegionDistances:
    """Distances [m] from each grasp's contact region to the parts (negative: parts inside it)."""

    preferred: torch.Tensor  # (B,) [m] soft minimum; `radius` when the object has no such part
    avoided: torch.Tensor  # (B,) [m] likewise for the avoided parts
    object: torch.Tensor  # (B,) [m] to the nearest point of the whole cloud


@dataclass(frozen=True)
class _Parts:
    """The object's points grouped for the task, with the cloud they came from (cache check)."""

    cloud: ObjectCloud
    grouped: PartPoints


@register("intention.region")
class RegionIntention(Criterion):
    """Task regions: the contact region on preferred parts, off avoided ones, near the object.

    The contact region is the box between the Panda finger pads (grasp frame: |x| <= opening/2,
    |y| <= finger width/2, z over the finger length); `s_k` is the signed distance from that box
    to object point k (negative inside). Over the preferred points P and the avoided points A
    take soft minima with temperature τ (`smoothing`),

        d_P = -τ log Σ_{k∈P} exp(-s_k / τ),    d_A likewise,    d_obj = min_k s_k,

        p = sigmoid(a) * sigmoid(b),   a = sharpness * (d_A - d_P),
                                       b = gate_sharpness * (radius - d_obj).

    Apart from the object, d_P and d_A are the distances to the nearest preferred and avoided
    points; once points lie inside the region, a = sharpness·τ·log(W_P / W_A) compares how many
    preferred and avoided points the fingers enclose (W the soft counts), so p rises smoothly
    while the grasp slides from an avoided part onto a preferred one, straddling included. The
    gate b sends p to ~0 once the region is more than `radius` from the cloud (the paper's
    zero; the logit stays finite with a gradient back towards the object). A part absent from
    the object counts as `radius` away. Which parts suit which task on which object kind is
    data: see `tasks.toml` (the `table` parameter merges a user file over it). The logit of the
    product is computed in log space, so steep sharpness values neither overflow nor lose their
    gradient.
    """

    params = builtin_params("intention.region")

    def __init__(self, **values: Any) -> None:
        super().__init__(**values)
        self._table: TaskTable | None = None

    @property
    def table(self) -> TaskTable:
        """The task table (built-in, merged with the user's `table` file), loaded once."""
        if self._table is None:
            self._table = task_table(self.settings["table"] or None)
        return self._table

    def task(self, context: Context) -> str:
        """The task this criterion scores: its `task` parameter, or the context's for `auto`."""
        task = self.settings["task"]
        if task != AUTO:
            return str(task)
        if context.task is None:
            raise BackendError(
                self.name,
                "no task was given: set it in the rule file, e.g. "
                'intention.region(task = "handover"), or say it on the command line, e.g. '
                '--say "hand over the scissors"',
            )
        return context.task

    def row(self, context: Context) -> TaskRow:
        """The table row (preferred and avoided parts) for the task and the object's kind."""
        kind = context.object.kind if context.object is not None else None
        return self.table.row(self.task(context), kind)

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        d = self.distances(T_world_grasp, context)
        s = self.settings
        a = s["sharpness"] * (d.avoided - d.preferred)  # (B,)
        b = s["gate_sharpness"] * (s["radius"] - d.object)  # (B,)
        return _logit_of_product(a, b)

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> RegionDistances:
        """The three region distances for grasps (B, 4, 4); `explain` reports these.

        Only the points near each grasp's contact region are visited (`region_kernel`), so
        the cost grows with the points near the grasps, not with the whole cloud.
        """
        parts = self._parts(context)
        s = self.settings
        region = context_hand(context).finger_region()
        d = region_distances(
            T_world_grasp, parts.grouped, float(s["smoothing"]), s["radius"], region
        )
        return RegionDistances(d[:, 0], d[:, 1], d[:, 2])

    def _parts(self, context: Context) -> _Parts:
        cloud = _labelled_cloud(self.name, context)
        key = f"{self.name}:{id(self)}:{self.settings['table']}:{self.task(context)}"
        cached = context.cache.get(key)
        if cached is not None and cached.cloud is cloud:
            return cached
        prefer_part, avoid_part = self.row(context).masks(cloud.part_names)  # (K,), (K,)
        labels = cloud.part_labels  # (N,) int
        parts = _Parts(cloud, group_points(cloud.points, prefer_part[labels], avoid_part[labels]))
        context.cache[key] = parts
        return parts


def _labelled_cloud(name: str, context: Context) -> ObjectCloud:
    cloud = context.object
    if cloud is None:
        raise BackendError(name, "needs the target object's point cloud (context.object)")
    if (cloud.part_labels is None or not cloud.part_names) and cloud.name:
        raise BackendError(
            name,
            f"{cloud.name} has no parts, so no task region can be scored on it; "
            + (cloud.parts_hint or "give its cloud part_labels and part_names"),
        )
    if cloud.part_labels is None or not cloud.part_names:
        raise BackendError(
            name,
            "needs part labels on the object cloud: pass part_labels (one index per point) and "
            "part_names, e.g. Context.from_arrays(points, part_labels=labels, "
            'part_names=("handle", "blade"), object_kind="knife")',
        )
    return cloud


def _logit_of_product(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """logit(sigmoid(a) * sigmoid(b)), finite with finite gradients for any finite a, b.

    log p = logσ(a) + logσ(b) and log(1 - p) = log(σ(-a) + σ(a) σ(-b)), both in log space.
    """
    log_p = torch.nn.functional.logsigmoid(a) + torch.nn.functional.logsigmoid(b)
    log_not_p = torch.logaddexp(
        torch.nn.functional.logsigmoid(-a),
        torch.nn.functional.logsigmoid(a) + torch.nn.functional.logsigmoid(-b),
    )
    return log_p - log_not_p
