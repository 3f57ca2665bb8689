"""What a run says before it executes when no grasp satisfies every level.

A robot stack (or a person) that is about to execute should learn, before anything moves,
which level no grasp reaches, the criterion that blocks it, and what the hand of the best grasp
is closest to in the perceived scene:

    no grasp reaches level 2 (reachable & clear & arm_clear): `clear` blocks (best p < 0.01
    among the 37 grasps that satisfy level 1); the hand of grasp 1 touches `board_2` (0 mm)
"""

from __future__ import annotations

import numpy as np

from gracelang.geometry.gripper import GripperModel, RobotLike, gripper_model
from gracelang.optim.result import OptimizationResult
from gracelang.report import SceneCloud

NEAR = 0.02  # [m] a body this close to the hand's boxes is named as what it hits


def infeasibility(
    result: OptimizationResult, cloud: SceneCloud | None = None, robot: RobotLike | None = None
) -> str | None:
    """None when some grasp satisfies every level; else the sentence above (the part about the
    hand, `robot`'s (the Panda's by default), only with a labelled `cloud`)."""
    evaluation = result.evaluation
    if not len(result):
        return None
    reached = int(result.level_satisfied.max())  # levels 1..reached hold for some grasp
    if reached >= evaluation.n_levels:
        return None
    columns = [k for k, lv in enumerate(evaluation.level_of) if lv == reached]
    names = [evaluation.criteria[k] for k in columns]
    keep = result.level_satisfied >= reached  # the grasps that satisfy every level above
    p = evaluation.probability_matrix.detach().numpy()[keep][:, columns]  # (n, C)
    best = p.max(axis=0)
    order = np.argsort(best)
    blocking = [f"`{names[k]}` (best p {_p(best[k])})" for k in order if best[k] <= 0.5]
    among = (
        f"among the {int(keep.sum())} grasps that satisfy level {reached}"
        if reached
        else f"among the {len(result)} grasps returned"
    )
    what = " and ".join(blocking) if blocking else "no single criterion; their product"
    verb = "blocks" if len(blocking) == 1 else "block"
    sentence = (
        f"no grasp reaches level {reached + 1} ({' & '.join(names)}): {what} {verb} ({among})"
    )
    first = int(np.flatnonzero(keep)[0])
    hand = gripper_model() if robot is None else gripper_model(robot)
    hit = _nearest_body(result.grasps[first].detach().numpy(), cloud, hand) if cloud else None
    if hit is not None:
        sentence += (
            f"; the hand of grasp {first + 1} comes within {hit[1] * 1000:.0f} mm of {hit[0]}"
        )
    return sentence


def _nearest_body(
    T_world_grasp: np.ndarray, cloud: SceneCloud, hand: GripperModel
) -> tuple[str, float] | None:
    """The body of the cloud (not the target) nearest to the open hand's boxes or the space its
    fingertips sweep as they close (a linkage's, `GripperModel.closing_sweep`), within NEAR."""
    focus = np.asarray(cloud.focus or (True,) * len(cloud.names), dtype=bool)
    others = ~focus[cloud.labels]  # (N,) not the target's points
    if not others.any():
        return None
    points = cloud.points_world[others]
    local = (points - T_world_grasp[:3, 3]) @ T_world_grasp[:3, :3]  # (M, 3) grasp frame
    boxes = hand.hand_boxes() + hand.closing_sweep()
    centers = np.stack([b.center for b in boxes])  # (K, 3)
    halves = np.stack([b.half_extents for b in boxes])
    q = np.abs(local[:, None, :] - centers[None]) - halves[None]  # (M, K, 3)
    outside = np.linalg.norm(np.clip(q, 0.0, None), axis=2)
    distance = (outside + np.clip(q.max(axis=2), None, 0.0)).min(axis=1)  # (M,) signed
    nearest = int(np.argmin(distance))
    if distance[nearest] > NEAR:
        return None
    label = cloud.names[cloud.labels[others][nearest]]
    return f"`{label}`", max(float(distance[nearest]), 0.0)


def _p(value: float) -> str:
    return f"{value:.2f}" if value >= 0.005 else "< 0.01"
