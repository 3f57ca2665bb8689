"""The job behind `gracec rank`: grasps from another tool, ranked (and refined, and executed)
under a rule hierarchy in a perceived scene.

It builds the world and the Context as the main job does (runner/job.py), evaluates every grasp
of the file, sorts them by U, writes them (grasps.npz and, on request, another tool's format),
optionally runs an optimizer from the best of them (`initial` grasps of `optimize`) and executes
the top ones: in U order, or in the file's own order (`keep_order`) to compare with the tool.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.optim import OptimizationResult, optimize, resolve_params
from gracelang.runner.arm_hints import pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.export import export_grasps, grasp_set
from gracelang.runner.job import execute_best, pick_target, run_folder
from gracelang.runner.ranking import Ranking, rank_grasps
from gracelang.runner.report import RunReport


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

    @property
    def seed(self) -> int:
        return int(self.overrides.get("seed") or 0)


@dataclass
class RankOutcome:
    report: RunReport
    ranking: Ranking
    refined: OptimizationResult | None
    folder: Path
    executed_from: str  # "rank", "file" or the refining method: whose top grasps ran


def run_rank(
    request: RankRequest, display: Display | None = None, hierarchy: Hierarchy | None = None
) -> RankOutcome:
    """Read, perceive, rank, (refine,) write, (execute,) report."""
    from gracelang import sim
    from gracelang.io import read_grasps

    display = display or Display()
    hierarchy = hierarchy or compile_file(request.rules)
    T_world_cam = read_pose(request.camera_pose) if request.camera_pose else None
    grasps = read_grasps(
        request.grasps, request.format, trusted=request.trusted, T_world_cam=T_world_cam
    )
    if not len(grasps):
        raise GraceRuntimeError(f"{request.grasps}: the file holds no grasps")
    scene = sim.load_scene(request.scene)
    target = pick_target(scene, request.target, None)
    method, params = "rank", dict[str, Any]()
    if request.refine:
        method, params = resolve_params(hierarchy, request.method, request.overrides)
    folder = run_folder(request.out, request.rules, request.scene)
    report = RunReport(
        str(request.rules), hierarchy.spec_hash, scene.name, target, request.seed,
        method, dict(params), criteria=list(hierarchy.criterion_names),
    )  # fmt: skip
    report.files["source"] = f"{request.grasps} ({grasps.meta.get('format')}, {len(grasps)})"
    with display.stage("world", f"building {scene.name}"):
        world = sim.build_world(scene, seed=request.seed)
    with world:
        try:
            with display.stage("perception", f"perceiving {target}"):
                context = sim.perceive(world, seed=request.seed, target=target).context(target)
        except GraceError as e:
            raise GraceRuntimeError(f"perception of '{target}' failed: {e}") from e
        with display.stage("ranking", f"evaluating {len(grasps)} grasps"):
            ranking = rank_grasps(hierarchy, grasps.T_world_grasp, context)
        _save(ranking.ranked, folder, "grasps", report, request, T_world_cam, ranking.order)
        refined = None
        if request.refine:
            initial = ranking.ranked.grasps[: int(params["samples"])]
            with display.stage("optimization", f"refining the best {len(initial)} ({method})"):
                refined = optimize(
                    hierarchy, context, method, initial=initial, progress=display.iteration,
                    **request.overrides,
                )  # fmt: skip
            _save(refined, folder, "refined", report, request, T_world_cam)
        chosen = refined or (ranking.in_file if request.keep_order else ranking.ranked)
        report.grasps_found = len(chosen)
        report.best_utility = float(chosen.utility.max())
        if request.execute:
            gate = chosen is not ranking.in_file  # another tool's order runs as it is
            hints = pregrasp_hints(hierarchy, context)
            execute_best(
                world, chosen, request.top, request.seed, report, target, display, gate, hints=hints
            )
    report.timings.update(display.timings)
    report.write(folder)
    return RankOutcome(report, ranking, refined, folder, chosen.method)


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


def _save(
    result: OptimizationResult,
    folder: Path,
    name: str,
    report: RunReport,
    request: RankRequest,
    T_world_cam: np.ndarray | None,
    order: np.ndarray | None = None,
) -> None:
    """NAME.npz in gracelang's format (with each grasp's file position for ranked grasps), and
    NAME-FORMAT.EXT when an export format was asked for."""
    from gracelang.io import write_grasps

    columns = {} if order is None else {"source_index": order.astype(np.float64)}
    path = write_grasps(folder / f"{name}.npz", grasp_set(result, **columns), "gracelang")
    report.files[name] = str(path)
    if request.export:
        exported = export_grasps(result, folder / name, request.export, T_world_cam)
        report.files[f"{name} ({request.export})"] = str(exported)
