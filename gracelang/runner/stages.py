"""The stages of a job: perceive, optimize, save, execute, render, write the page.

Each stage is a function with one job; inside a `Run` it is timed and shown on the display, and
a problem of the world raises `NoGrasp` (runner/pipeline.py). The jobs (job.py, sensor_job.py,
rank_job.py, compare_job.py), the service and the bench trials compose these and nothing else.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from functools import partial
from typing import TYPE_CHECKING, Any

import torch

from gracelang.artifacts import ExecutedGrasp, RunReport
from gracelang.artifacts.folder import RunFolder
from gracelang.artifacts.page import (
    drawn_grasps,
    drawn_opening,
    no_drawn_grasps,
    scene_cloud,
    write_run_page,
)
from gracelang.artifacts.trajectories import save_trajectory
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context
from gracelang.criteria.hand import context_hand
from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.optim import OptimizationResult, optimize, resolve_params
from gracelang.optim.pool import constraint_columns
from gracelang.report import MAX_GRASPS
from gracelang.robots import DEFAULT_ROBOT
from gracelang.runner.arm_hints import HintFn
from gracelang.runner.display import Display
from gracelang.runner.executing import Executor
from gracelang.runner.pipeline import NoGrasp, Perceived, Run
from gracelang.sampling import SamplingError

if TYPE_CHECKING:
    from pathlib import Path

    from gracelang.intent import Intent
    from gracelang.scenes import Scene
    from gracelang.sim import TrialOutcome, World


def read_intent(say: str | None) -> Intent | None:
    """The task and object a sentence asks for; None without one; an error if it names no task."""
    if not say:
        return None
    from gracelang.intent import read_intent as read

    intent = read(say)
    if intent.task is None:
        raise GraceRuntimeError(f"could not read a task from {say!r}: {intent.reason}")
    return intent


def intent_json(intent: Intent | None) -> dict[str, Any] | None:
    return None if intent is None else json.loads(intent.to_json())


def pick_target(scene: Scene, name: str | None, named_kind: str | None = None) -> str:
    """The object to grasp: given, else the one the sentence names, else the scene's target."""
    names = [o.name for o in scene.objects]
    if name:
        if name not in names:
            raise GraceRuntimeError(
                f"scene '{scene.name}' has no object '{name}'; objects: {', '.join(names)}"
            )
        return name
    if named_kind:
        matches = [o.name for o in scene.objects if named_kind in (o.kind, o.name)]
        if not matches:
            raise GraceRuntimeError(
                f"the sentence names a {named_kind}, but scene "
                f"'{scene.name}' has none; objects: {', '.join(names)}"
            )
        preferred = [m for m in matches if m in scene.targets]
        return (preferred or matches)[0]
    return scene.target


def new_report(
    rules: Path,
    hierarchy: Hierarchy,
    scene: str,
    target: str,
    seed: int,
    method: str | None,
    overrides: Mapping[str, Any],
    intent: Intent | None = None,
    **fields: Any,
) -> RunReport:
    """The report a job starts from: what was asked, with the method's resolved parameters
    (`method = "rank"` for a ranking without an optimizer)."""
    params: Mapping[str, Any] = {}
    if method != "rank":
        method, params = resolve_params(hierarchy, method, overrides)
    return RunReport(
        rules=str(rules),
        spec_hash=hierarchy.spec_hash,
        scene=scene,
        target=target,
        seed=seed,
        method=str(method),
        params=dict(params),
        task=intent.task if intent else None,
        intent=intent_json(intent),
        criteria=list(hierarchy.criterion_names),
        **fields,
    )


def perceive_scene(
    display: Display,
    world: World,
    target: str,
    seed: int = 0,
    task: str | None = None,
    robot: str = DEFAULT_ROBOT,
) -> Perceived:
    """The simulated cameras' view of `target`: the criteria's context (for `robot`, a shipped
    name or a description file) and the page's cloud."""
    from gracelang import sim

    try:
        with display.stage("perception", f"perceiving {target}"):
            cameras = partial(display.progress, "  cameras")
            perception = sim.perceive(world, seed=seed, target=target, progress=cameras)
            context = perception.context(target, task=task, robot=robot)
            cloud = scene_cloud(perception, context, target)
    except GraceError as e:
        raise NoGrasp(f"perception of '{target}' failed: {e}") from e
    return Perceived(target, context, cloud)


def optimize_grasps(
    display: Display,
    report: RunReport,
    hierarchy: Hierarchy,
    context: Context,
    method: str | None,
    overrides: Mapping[str, Any],
    stage: str = "optimization",
    label: str | None = None,
    **options: Any,
) -> OptimizationResult:
    """Optimize, timed and shown; what was found goes into `report`."""
    try:
        with display.stage(stage, label or f"optimizing ({report.method})"):
            result = optimize(
                hierarchy, context, method, progress=display.iteration, **options, **overrides
            )
    except SamplingError as e:
        raise NoGrasp(f"the sampler found no candidate: {e}") from e
    record_found(report, result)
    report.timings["sampling"] = result.timings["sampling"]
    return result


def specialize(hierarchy: Hierarchy, context: Context, report: RunReport) -> Hierarchy:
    """The hierarchy in the perceived situation (its `when` conditions decided by the task,
    the target's kind and parts); the report lists the criteria that apply there."""
    here = hierarchy.specialize(context)
    report.criteria = list(here.criterion_names)
    return here


def record_found(report: RunReport, result: OptimizationResult) -> None:
    report.grasps_found = len(result)
    report.best_utility = float(result.utility.max()) if len(result) else None
    report.iterations, report.deadline_cut = result.iterations, result.deadline_cut


def eligible_grasps(
    result: OptimizationResult,
    top: int,
    report: RunReport,
    min_level: int = 1,
    hierarchy: Hierarchy | None = None,
) -> list[int]:
    """The indices among the `top` best that meet every requirement (`require`) and whose first
    `min_level` levels hold.

    None such: where no grasp meets the requirements, or with `min_level` 1, the run has no
    grasp (`NoGrasp`, naming the requirement); above 1 the run refuses to execute the grasps
    it found (`report.refusal`) and returns no index. With the (specialized) `hierarchy`, a
    requirement that only infeasible grasps meet is `NoGrasp` too (see `requirement_blocks`)."""
    blocked = requirement_blocks(result, hierarchy) if hierarchy is not None else None
    if blocked:
        raise NoGrasp(blocked)
    top_ones = range(min(top, len(result)))
    met = result.evaluation.requirements_met
    eligible = [i for i in top_ones if result.level_satisfied[i] >= min_level and bool(met[i])]
    if eligible:
        return eligible
    if len(result) and not bool(met.any()):
        unmet = ", ".join(f"`{name}`" for name in result.evaluation.unmet_requirements(0))
        raise NoGrasp(f"no grasp meets the requirement {unmet}: nothing is executed")
    if min_level <= 1:
        best = result.evaluation.level_probabilities[0, 0].item()
        raise NoGrasp(
            f"no grasp satisfies priority 1 (best P = {best:.3g} ≤ 0.5; "
            f"see the p columns for the criterion that fails)"
        )
    reached = int(result.level_satisfied.max()) if len(result) else 0
    report.refusal = (
        f"no grasp reaches level {min_level} (--min-level {min_level}); the best reaches "
        f"level {reached}: nothing executed"
    )
    return []


def requirement_blocks(result: OptimizationResult, hierarchy: Hierarchy) -> str | None:
    """Why no grasp may be executed although some meet the requirements, or None.

    A requirement (`require`) is a hard constraint: executing a grasp that meets it but fails a
    constraint criterion (every criterion but the task preferences, as for the feasible pool),
    where grasps that break the requirement would hold every constraint, is trying the
    infeasible to keep the rule. Among every grasp the optimizer scored (its pool and its final
    population), if some hold every constraint but none of those meets the requirements, the
    run has no grasp, and the message names the requirement."""
    final = result.evaluation
    if not final.requirements or not len(result):
        return None
    scored = final.with_logits(torch.cat([result.initial.logits, final.logits]).detach())
    columns = list(constraint_columns([c.backend for c in hierarchy.spec.criteria]))
    feasible = (scored.probability_matrix[:, columns] > 0.5).all(dim=1)
    if not bool(feasible.any()) or bool((feasible & scored.requirements_met).any()):
        return None
    first = int(torch.nonzero(feasible)[0])
    names = ", ".join(f"`{n}`" for n in scored.unmet_requirements(first))
    return (
        f"no feasible grasp meets the requirement {names}: the {int(feasible.sum())} scored "
        "grasps that hold every constraint all break it; nothing is executed"
    )


def execute_grasps(
    display: Display,
    report: RunReport,
    world: World,
    result: OptimizationResult,
    indices: list[int],
    seed: int,
    target: str,
    executor: Executor | None = None,
    hints: HintFn | None = None,
    stage: str = "execution",
    folder: RunFolder | None = None,
) -> None:
    """Execute the grasps at `indices` (in that order) and record each outcome in `report`.

    `executor` may run them in worker processes (the same outcomes); default: here, one after
    the other. `hints` gives each grasp's pre-grasp arm as the criteria judged it. With
    `folder`, each trial that closed the hand writes its arm trajectory there."""
    if not indices:
        return
    executor = executor or Executor(world.scene, world.seed, robot=world.robot_name)
    report.execution = {"motion": executor.motion, "extraction": executor.extraction}

    def done(n: int, outcome: TrialOutcome) -> None:
        i = indices[n - 1]
        report.executed.append(
            ExecutedGrasp(
                rank=i + 1,
                utility=float(result.utility[i]),
                success=outcome.success,
                category=outcome.category,
                detail=outcome.detail,
                seconds=sum(outcome.timings.values()),
                **_grip(outcome),
            )
        )
        if folder is not None and outcome.trajectory is not None:
            save_trajectory(folder, report, i + 1, outcome.trajectory)
        display.trial(n, len(indices), outcome.category)

    with display.stage(stage, f"executing {len(indices)} grasps"):
        grasps = [result.grasps[i].numpy() for i in indices]
        arms = hints(result.grasps[indices]) if hints is not None else None
        executor.run(world, grasps, target, [seed + i for i in indices], done, arms)


def _grip(outcome: TrialOutcome) -> dict[str, Any]:
    """ExecutedGrasp's firm-success fields from a trial's outcome."""
    grip = outcome.grip
    if grip is None:
        return {"firm": False}
    return {"firm": outcome.firm, "rise": grip.rise, "rotation": grip.rotation, "slip": grip.slip}


def render_picture(run: Run, world: World, result: OptimizationResult, target: str) -> None:
    """grasps.png: the scene with the best MAX_GRASPS grasps coloured by U."""
    from gracelang import sim

    n = min(len(result), MAX_GRASPS)
    with run.display.stage("render", f"rendering {n} grasps"):
        png = sim.render_scene_png(
            world,
            run.folder.path("grasps.png"),
            result.grasps[:n].numpy(),
            result.utility[:n],
            target=target,
        )
    run.report.files["picture"] = run.folder.published(png)


def page_at_close(run: Run, hierarchy: Hierarchy) -> None:
    """Write report.html when the run closes, once something was perceived: the cloud and the
    best grasps of the run's result, or the cloud alone if it has none."""

    def write() -> None:
        perceived = run.perceived
        if perceived is None or perceived.cloud is None:
            return
        report, result = run.report, run.result
        here = hierarchy.specialize(perceived.context)
        hand = context_hand(perceived.context)
        grasps = (
            drawn_grasps(report.method, result, report.executed, drawn_opening(here), hand)
            if result is not None
            else no_drawn_grasps(report.method, here)
        )
        with run.display.stage("report", "writing report.html"):
            write_run_page(
                run.folder, report, grasps, perceived.cloud, perceived.context.T_world_base
            )

    run.at_close(write)
