"""`collision.boxes`: signed distance from the environment cloud to the gripper boxes."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.catalog import builtin_params
from gracelang.criteria.collision import point_boxes, sphere_tree
from gracelang.criteria.collision.sphere_tree import SphereTree
from gracelang.criteria.hand import context_hand, hand_opening, or_hand
from gracelang.criteria.registry import register
from gracelang.geometry.gripper import DEFAULT, GripperModel, HandBox
from gracelang.geometry.validate import require_grasps

if TYPE_CHECKING:
    from gracelang.context import Context

SATURATION = 20.0  # logit at which the horizon sits: beyond it p > 1 - 2e-9 and is not refined
CACHE_KEY = "collision.boxes/cloud"


def obstacle_points(context: Context, with_object: bool) -> np.ndarray | None:
    """The environment cloud, and the target's own points when the hand must not hit it either
    (they never lie inside a finger or the palm of a good grasp: they sit between the pads)."""
    candidates = [context.environment_points]
    if with_object and context.object is not None:
        candidates.append(context.object.points)
    parts = [p for p in candidates if p is not None and len(p)]
    return np.concatenate(parts) if parts else None


def cloud_index(context: Context, with_object: bool = False) -> SphereTree | None:
    """Sphere tree of the obstacle cloud, built once per context (None if empty)."""
    key = (context.environment_points, context.object, with_object)  # held: ids stay valid
    cached = context.cache.get((CACHE_KEY, with_object))
    if cached is not None and all(a is b for a, b in zip(cached[0], key, strict=True)):
        return cached[1]
    points = obstacle_points(context, with_object)
    if points is None:
        return None
    tree = sphere_tree.build(points)
    context.cache[(CACHE_KEY, with_object)] = (key, tree)
    return tree


def swept_boxes(
    centers: np.ndarray, halves: np.ndarray, back: float
) -> tuple[np.ndarray, np.ndarray]:
    """Boxes (K, 3), (K, 3) grown by `back` [m] towards -z: the volume a pure approach sweeps."""
    centers, halves = centers.copy(), halves.copy()
    centers[:, 2] -= back / 2
    halves[:, 2] += back / 2
    return centers, halves


def _arrays(boxes: tuple[HandBox, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Centres and half extents (K, 3) of boxes, (0, 3) each when there are none."""
    if not boxes:
        return np.zeros((0, 3)), np.zeros((0, 3))
    return np.stack([b.center for b in boxes]), np.stack([b.half_extents for b in boxes])


@register("collision.boxes")
class BoxesCollision(Criterion):
    """Clearance: p = σ(C_c (d_min - clearance)), d_min over points and gripper boxes.

    The paper's formulation: the hand as boxes in the grasp frame (the context robot's palm
    and two fingers at `opening`, its max opening by default, and the wrist behind the palm
    where the description gives one, grown by `padding`, the gripper's by default), the signed
    distance of every obstacle point to every box, and a smooth minimum
    d_min = -τ log Σ exp(-sd/τ) with τ = `smoothing` (a lower bound of the hard minimum by at
    most τ ln n, so it errs towards "in collision"). The sum also holds one term at the horizon
    H = clearance + SATURATION/C + SATURATION·τ, so points beyond H are not needed and the logit
    saturates smoothly near +SATURATION. Gradients by autograd.
    Obstacles: the environment cloud and, with `object`, the target's own points. An empty
    cloud means nothing to hit: d_min = H.
    With `approach` > 0 (by default the gripper's pre-grasp distance) each box is swept back
    along -z by that length: the hand's straight path
    in from the pre-grasp must be clear as well as its final pose (the executor moves that way).
    Where the pads move out along +z as they close (a linkage's), the space the fingertips
    sweep at the grasp is a box too (`GripperModel.closing_sweep`).
    """

    params = builtin_params("collision.boxes")

    @property
    def horizon(self) -> float:
        s = self.settings
        return float(s["clearance"] + SATURATION / s["sharpness"] + SATURATION * s["smoothing"])

    def boxes(self, hand: GripperModel = DEFAULT) -> tuple[np.ndarray, np.ndarray]:
        """Centres and half extents (K, 3) [m] in the grasp frame of `hand` (the default
        robot's unless given): palm, fingers, wrist, swept back. `opening`, `padding` and
        `approach` left out are the gripper's max opening, padding and pre-grasp distance."""
        s = self.settings
        opening = hand_opening(self.name, s["opening"], hand)
        padding = or_hand(s["padding"], hand.default_padding)
        boxes = hand.box_arrays(opening, padding, wrist=True)
        return swept_boxes(*boxes, or_hand(s["approach"], hand.pregrasp_distance))

    def closing_sweep(self, hand: GripperModel = DEFAULT) -> tuple[np.ndarray, np.ndarray]:
        """Centres and half extents (S, 3) [m] of where `hand`'s fingertips move out along +z
        as they close at the grasp (a linkage's; `GripperModel.closing_sweep`), grown by the
        padding; S = 0 for parallel fingers."""
        s = self.settings
        opening = hand_opening(self.name, s["opening"], hand)
        sweep = hand.closing_sweep(opening, or_hand(s["padding"], hand.default_padding))
        return _arrays(sweep)

    def distances(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """d_min (B,) [m], differentiable w.r.t. the grasps.

        The closing sweep spans the space between the tips, where the object is, so it is
        measured against the environment alone and joined to the hand's in the smooth minimum.
        """
        require_grasps(T_world_grasp, self.name)
        tree = cloud_index(context, self.settings["object"])
        B = T_world_grasp.shape[0]
        if tree is None or B == 0:
            return torch.full((B,), self.horizon, dtype=torch.float64) + 0 * T_world_grasp.sum()
        hand = context_hand(context)
        tau = self.settings["smoothing"]
        d_min = point_boxes.smooth_min_distance(
            T_world_grasp, tree, *self.boxes(hand), tau, self.horizon
        )
        sweep = self.closing_sweep(hand)
        environment = cloud_index(context, False) if len(sweep[0]) else None
        if environment is None:
            return d_min
        d_sweep = point_boxes.smooth_min_distance(
            T_world_grasp, environment, *sweep, tau, self.horizon
        )
        return -tau * torch.logsumexp(torch.stack([d_min, d_sweep]) / -tau, 0)

    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        d_min = self.distances(T_world_grasp, context)
        return self.settings["sharpness"] * (d_min - self.settings["clearance"])
