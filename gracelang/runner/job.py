"""The main job, `gracec RULES --scene NAME`: perceive, optimize, save, execute, render, write.

The one place that joins the simulated world and the optimizer (`sim` never imports `optim`);
each step is a stage of runner/stages.py inside a `Run` (runner/pipeline.py), which owns the
failure policy and the staged run folder.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gracelang.artifacts import RunFolder, RunReport
from gracelang.artifacts.grasp_files import save_grasps
from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.explanation.feasibility import infeasibility
from gracelang.optim import OptimizationResult
from gracelang.runner import stages
from gracelang.runner.arm_hints import pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.executing import Executor
from gracelang.runner.pipeline import Perceived, Run
from gracelang.runner.request import RunRequest


@dataclass
class RunOutcome:
    report: RunReport
    result: OptimizationResult | None
    folder: Path
    perceived: Perceived | None = None  # what the run perceived (None: nothing)
    # (4, 4) the target's settled pose, the one the grasps were planned on (None: no world)
    T_world_target: np.ndarray | None = None


def run_job(
    request: RunRequest, display: Display | None = None, hierarchy: Hierarchy | None = None
) -> RunOutcome:
    """Run the whole job and publish its folder; problems of the world end in `no grasp`.

    `hierarchy` replaces compiling `request.rules` (the benchmarks derive ablated hierarchies
    from a rules file); `request.rules` is then only recorded in the report.
    """
    from gracelang import sim

    hierarchy = hierarchy or compile_file(request.rules)
    intent = stages.read_intent(request.say)
    scene = sim.load_scene(request.scene)
    target = stages.pick_target(scene, request.target, intent.object if intent else None)
    report = stages.new_report(
        request.rules, hierarchy, scene.name, target, request.seed, request.method,
        request.overrides, intent,
    )  # fmt: skip
    folder = RunFolder.create(request.out, request.rules, request.scene)
    workers = request.workers if request.execute else 1
    executor = Executor.start(
        scene, request.seed, workers, request.extraction, request.motion, request.robot
    )
    run = Run(folder, {"report.json": report}, display)
    T_world_target = None
    try:
        with run:
            stages.page_at_close(run, hierarchy)
            with run.display.stage("world", f"building {scene.name}"):
                world = sim.build_world(scene, seed=request.seed, robot=request.robot)
            with world:
                run.perceived = perceived = stages.perceive_scene(
                    run.display, world, target, request.seed, report.task, request.robot
                )
                T_world_target = world.object_pose(target)
                here = stages.specialize(hierarchy, perceived.context, report)
                run.result = result = stages.optimize_grasps(
                    run.display, report, here, perceived.context, request.method,
                    request.overrides,
                )  # fmt: skip
                save_grasps(result, folder, report, export=request.export)
                robot = perceived.context.robot_description
                report.infeasible = infeasibility(result, perceived.cloud, robot)
                if report.infeasible:
                    run.display.note(f"not every level holds: {report.infeasible}")
                if request.execute:
                    top = request.top or int(result.params.get("top", 10))
                    chosen = stages.eligible_grasps(result, top, report, request.min_level, here)
                    hints = pregrasp_hints(here, perceived.context)
                    stages.execute_grasps(
                        run.display, report, world, result, chosen, request.seed, target,
                        executor, hints, folder=folder,
                    )  # fmt: skip
                if request.render:
                    stages.render_picture(run, world, result, target)
    finally:
        executor.close()
    return RunOutcome(
        report, run.result, run.published or folder.final, run.perceived, T_world_target
    )
