"""The job behind `gracec rank`: grasps from another tool, ranked (and refined, and executed)
under a rule hierarchy in a perceived scene.

It perceives the scene as the main job does (the same stages), evaluates every grasp of the
file, sorts them by U, writes them (ranked.npz's format is grasps.npz's; on request also another
tool's format), optionally runs an optimizer from the best of them (`initial` grasps of
`optimize`) and executes the top ones: in U order, or in the file's own order (`keep_order`) to
compare with the tool.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gracelang.artifacts import RunFolder, RunReport
from gracelang.artifacts.grasp_files import save_grasps
from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context
from gracelang.errors import GraceRuntimeError
from gracelang.optim import OptimizationResult
from gracelang.robots import DEFAULT_ROBOT
from gracelang.runner import stages
from gracelang.runner.arm_hints import pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.pipeline import Run


@dataclass(frozen=True)
class RankRequest:
    rules: Path
    grasps: Path  # a grasp file in any gracelang.io format
    scene: str  # built-in name or path of a scene file
    format: str | None = None  # default: guessed from the file
    trusted: bool = False  # allow formats that unpickle (Contact-GraspNet)
    camera_pose: Path | None = None  # 4×4 pose of the file's frame (camera) in the world
    target: str | None = None  # default: the scene's
    top: int = 10  # grasps shown and executed
    keep_order: bool = False  # execute in the file's order instead of by U
    refine: bool = False  # run the optimizer from the best `samples` ranked grasps
    execute: bool = False
    export: str | None = None  # also write the ranked (and refined) grasps in this format
    out: Path | None = None  # default: a new folder under runs/
    method: str | None = None  # the refining optimizer; default: the file's, else grace
    overrides: dict[str, Any] = field(default_factory=dict)  # seed, samples, steps, ...
    min_level: int = 1  # execute only grasps whose levels 1..min_level hold
    robot: str = DEFAULT_ROBOT  # the robot the criteria model: a shipped name or a description file

    @property
    def seed(self) -> int:
        return int(self.overrides.get("seed") or 0)


@dataclass
class RankOutcome:
    report: RunReport
    ranking: Ranking | None  # None: nothing was perceived
    refined: OptimizationResult | None
    folder: Path
    executed_from: str  # "rank", "file" or the refining method: whose top grasps ran


CHUNK = 1024  # grasps per criteria call: bounds the memory of the distance computations


@dataclass(frozen=True)
class Ranking:
    """Given grasps under a hierarchy, as results so that saving and executing treat them alike."""

    ranked: OptimizationResult  # by U, best first (stable: ties keep the file's order)
    in_file: OptimizationResult  # in the file's order
    order: np.ndarray  # (N,) the file position of each ranked grasp


def rank_grasps(hierarchy: Hierarchy, T_world_grasp: np.ndarray, context: Context) -> Ranking:
    """Evaluate (N, 4, 4) grasps in chunks of CHUNK and sort them by U."""
    T = torch.from_numpy(np.ascontiguousarray(T_world_grasp, dtype=np.float64))
    with torch.no_grad():
        logits = torch.cat(
            [hierarchy.logits(T[i : i + CHUNK], context) for i in range(0, len(T), CHUNK)]
        )
    in_file = hierarchy.evaluate_logits(logits)
    order = torch.sort(in_file.utility, descending=True, stable=True).indices
    ranked = hierarchy.evaluate_logits(logits[order])
    n = len(T)
    return Ranking(
        OptimizationResult("rank", {}, T[order], ranked, in_file, (), {}, n),
        OptimizationResult("file", {}, T, in_file, in_file, (), {}, n),
        order.numpy(),
    )


def run_rank(
    request: RankRequest, display: Display | None = None, hierarchy: Hierarchy | None = None
) -> RankOutcome:
    """Read, perceive, rank, (refine,) write, (execute,) report."""
    from gracelang import sim
    from gracelang.io import read_grasps

    hierarchy = hierarchy or compile_file(request.rules)
    T_world_cam = read_pose(request.camera_pose) if request.camera_pose else None
    grasps = read_grasps(
        request.grasps, request.format, trusted=request.trusted, T_world_cam=T_world_cam
    )
    if not len(grasps):
        raise GraceRuntimeError(f"{request.grasps}: the file holds no grasps")
    scene = sim.load_scene(request.scene)
    target = stages.pick_target(scene, request.target)
    method = request.method if request.refine else "rank"
    report = stages.new_report(
        request.rules, hierarchy, scene.name, target, request.seed, method, request.overrides
    )
    report.files["source"] = f"{request.grasps} ({grasps.meta.get('format')}, {len(grasps)})"
    folder = RunFolder.create(request.out, request.rules, request.scene)
    ranking, refined, chosen = None, None, None
    with Run(folder, {"report.json": report}, display) as run:
        with run.display.stage("world", f"building {scene.name}"):
            world = sim.build_world(scene, seed=request.seed, robot=request.robot)
        with world:
            context = stages.perceive_scene(
                run.display, world, target, request.seed, robot=request.robot
            ).context
            hierarchy = stages.specialize(hierarchy, context, report)
            with run.display.stage("ranking", f"evaluating {len(grasps)} grasps"):
                ranking = rank_grasps(hierarchy, grasps.T_world_grasp, context)
            order = {"source_index": ranking.order.astype(np.float64)}
            save_grasps(ranking.ranked, folder, report, "grasps", request.export, T_world_cam,
                        **order)  # fmt: skip
            if request.refine:
                initial = ranking.ranked.grasps[: int(report.params["samples"])]
                label = f"refining the best {len(initial)} ({report.method})"
                refined = stages.optimize_grasps(
                    run.display, report, hierarchy, context, request.method,
                    request.overrides, label=label, initial=initial,
                )  # fmt: skip
                save_grasps(refined, folder, report, "refined", request.export, T_world_cam)
            chosen = refined or (ranking.in_file if request.keep_order else ranking.ranked)
            stages.record_found(report, chosen)
            if request.execute:
                _execute(run, world, chosen, ranking, request, hierarchy, context)
    return RankOutcome(
        report, ranking, refined, run.published or folder.final,
        chosen.method if chosen is not None else "rank",
    )  # fmt: skip


def _execute(
    run: Run,
    world: Any,
    chosen: OptimizationResult,
    ranking: Ranking,
    request: RankRequest,
    hierarchy: Hierarchy,
    context: Context,
) -> None:
    """Another tool's order runs as it is; ranked or refined grasps pass the level gate."""
    if chosen is ranking.in_file:
        indices = list(range(min(request.top, len(chosen))))
    else:
        indices = stages.eligible_grasps(
            chosen, request.top, run.report, request.min_level, hierarchy
        )
    hints = pregrasp_hints(hierarchy, context)
    stages.execute_grasps(
        run.display, run.report, world, chosen, indices, request.seed, run.report.target,
        hints=hints, folder=run.folder,
    )  # fmt: skip


def read_pose(path: Path) -> np.ndarray:
    """A 4×4 pose from .npy, .json (nested lists) or whitespace-separated text."""
    try:
        if path.suffix.lower() == ".npy":
            pose = np.load(path, allow_pickle=False)
        elif path.suffix.lower() == ".json":
            pose = np.asarray(json.loads(path.read_text(encoding="utf-8")), dtype=np.float64)
        else:
            pose = np.loadtxt(path, dtype=np.float64)
    except (OSError, ValueError) as e:
        raise GraceRuntimeError(f"{path}: cannot read a 4×4 camera pose ({e})") from e
    if np.shape(pose) != (4, 4):
        raise GraceRuntimeError(f"{path}: a camera pose of shape {np.shape(pose)}; expected 4×4")
    return np.asarray(pose, dtype=np.float64)
