"""A run's `report.html`: what the cameras saw, and the grasps with what the criteria said.

The cloud is the perceived one (all cameras fused, cropped round the target): the target's
points with their part labels, as the criteria see them, and every other body by name. The
grasps, probabilities and levels are the optimizer's result; outcomes are the executed ones.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gracelang.artifacts.folder import RunFolder
from gracelang.artifacts.run_report import ExecutedGrasp, RunReport
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context
from gracelang.errors import GraceRuntimeError
from gracelang.geometry.gripper import DEFAULT, GripperModel
from gracelang.optim import OptimizationResult
from gracelang.report import MAX_GRASPS, DrawnGrasps, Outcome, SceneCloud, write_report_html

if TYPE_CHECKING:
    from gracelang.sim.perception import Perception

VIEW_MARGIN = 0.25  # [m] scene points kept round the target's cloud


def scene_cloud(perception: Perception, context: Context, target: str) -> SceneCloud:
    """The target by part (from the criteria's context) and the other bodies by name, nearby."""
    if context.object is None:
        raise GraceRuntimeError(f"the context has no cloud of '{target}' to report")
    world = perception.world
    names = world.body_names()
    skip = {world.objects[target].body, world.robot.body if world.robot is not None else -2}
    own = context.object.points  # (N, 3) [m]
    lo, hi = own.min(axis=0) - VIEW_MARGIN, own.max(axis=0) + VIEW_MARGIN
    near = np.all((perception.points_world >= lo) & (perception.points_world <= hi), axis=1)
    near &= ~np.isin(perception.body_ids, list(skip))
    bodies, body_labels = np.unique(perception.body_ids[near], return_inverse=True)
    parts = context.object.part_names or ("object",)
    part_labels = context.object.part_labels
    part_labels = np.zeros(len(own), int) if part_labels is None else part_labels
    label_names = [names.get(int(b), f"body {b}") for b in bodies]
    label_names += [f"{target}: {p}" for p in parts]
    return SceneCloud(
        np.concatenate([perception.points_world[near], own]),
        np.concatenate([body_labels, len(bodies) + part_labels]),
        tuple(label_names),
        (False,) * len(bodies) + (True,) * len(parts),
    )


def drawn_opening(hierarchy: Hierarchy) -> float | None:
    """[m] the hand's opening as the collision criterion checks it (its `opening` parameter);
    None without one: the report's default, fully open as the executor approaches."""
    for criterion in hierarchy.spec.criteria:
        opening = criterion.params.get("opening")
        if criterion.backend.startswith("collision.") and isinstance(opening, int | float):
            return float(opening)
    return None


def drawn_grasps(
    name: str,
    result: OptimizationResult,
    executed: list[ExecutedGrasp],
    opening: float | None = None,
    hand: GripperModel = DEFAULT,
) -> DrawnGrasps:
    """The best MAX_GRASPS of the result (it is sorted by U) as one side of a report, with the
    outcomes of the grasps that were executed, drawn with `hand` (the context robot's gripper)
    at `opening` (fully open when None)."""
    evaluation, n = result.evaluation, min(len(result), MAX_GRASPS)
    drawn = DrawnGrasps(
        name,
        result.grasps[:n].detach().numpy(),
        result.utility[:n],
        tuple(evaluation.criteria),
        tuple(evaluation.level_of),
        evaluation.probability_matrix[:n].detach().numpy(),
        result.level_satisfied[:n],
        {g.rank - 1: _outcome(g) for g in executed if g.rank <= n},
        opening,
        hand,
    )
    return drawn


def _outcome(g: ExecutedGrasp) -> Outcome:
    return Outcome(g.success, g.category, g.detail, g.firm, g.grip_text())


def no_drawn_grasps(name: str, hierarchy: Hierarchy) -> DrawnGrasps:
    """An empty set (the run found no grasp): the page still shows what the cameras saw."""
    spec = hierarchy.spec
    n = len(spec.criterion_names)
    return DrawnGrasps(
        name,
        np.zeros((0, 4, 4)),
        np.zeros(0),
        tuple(spec.criterion_names),
        tuple(spec.level_of),
        np.zeros((0, n)),
        np.zeros(0, int),
    )


def write_run_page(
    folder: RunFolder,
    report: RunReport,
    grasps: DrawnGrasps,
    cloud: SceneCloud,
    T_world_base: np.ndarray,
) -> None:
    """`report.html` in the run folder, the camera on the robot's side of the target, as the
    PNG's is; listed in the report's files."""
    on_target = np.asarray(cloud.focus, dtype=bool)[cloud.labels]  # (N,) the target's points
    toward = np.asarray(T_world_base)[:3, 3] - cloud.points_world[on_target].mean(axis=0)
    meta = {
        "rules": Path(report.rules).name,
        "scene": report.scene,
        "target": report.target,
        "task": report.task or "–",
        "method": report.method,
        "seed": report.seed,
        "spec": report.spec_hash[:12],
        "outcome": f"{report.successes}/{len(report.executed)} executed succeeded"
        f" ({report.firm_successes} firm)"
        if report.executed
        else report.no_grasp_reason or report.refusal or "not executed",
    }
    title = f"{Path(report.rules).stem} on {report.scene} / {report.target}"
    path = write_report_html(folder.path("report.html"), cloud, grasps, title, meta, toward)
    report.files["html"] = folder.published(path)
