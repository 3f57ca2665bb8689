"""The main job: compile, read the intent, perceive, optimize, execute, report.

This is the one place that joins the simulated world and the optimizer (DESIGN.md §2: `sim`
never imports `optim`); everything it calls is also usable on its own.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context
from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.optim import OptimizationResult, optimize, resolve_params
from gracelang.report import GraspSet, SceneCloud
from gracelang.runner.arm_hints import HintFn, pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.executing import Executor
from gracelang.runner.export import export_grasps
from gracelang.runner.report import ExecutedGrasp, RunReport
from gracelang.runner.report_html import (
    drawn_opening,
    grasp_set,
    no_grasps,
    scene_cloud,
    write_run_html,
)
from gracelang.runner.request import RunRequest
from gracelang.sampling import SamplingError

if TYPE_CHECKING:
    from gracelang.intent import Intent
    from gracelang.scenes import Scene
    from gracelang.sim import TrialOutcome, World


@dataclass
class RunOutcome:
    report: RunReport
    result: OptimizationResult | None
    folder: Path


def run_job(
    request: RunRequest, display: Display | None = None, hierarchy: Hierarchy | None = None
) -> RunOutcome:
    """Run the whole job and write its folder; problems of the world end in `no grasp`.

    `hierarchy` replaces compiling `request.rules` (the benchmarks derive ablated hierarchies
    from a rules file); `request.rules` is then only recorded in the report.
    """
    from gracelang import sim

    display = display or Display()
    hierarchy = hierarchy or compile_file(request.rules)
    intent = _read_intent(request.say)
    scene = sim.load_scene(request.scene)
    target = pick_target(scene, request.target, intent.object if intent else None)
    method, params = resolve_params(hierarchy, request.method, request.overrides)
    folder = run_folder(request.out, request.rules, request.scene)
    report = RunReport(
        str(request.rules),
        hierarchy.spec_hash,
        scene.name,
        target,
        request.seed,
        method,
        dict(params),
        intent.task if intent else None,
        _intent_json(intent),
        list(hierarchy.criterion_names),
    )
    executor = Executor.start(
        scene, request.seed, request.workers if request.execute else 1, request.extraction
    )
    with display.stage("world", f"building {scene.name}"):
        world = sim.build_world(scene, seed=request.seed)
    with world:
        try:
            seen = _perceive(world, request, report, target, display)
            result = (
                optimize_into_report(
                    hierarchy, seen[0], request.method, request.overrides, report, display
                )
                if seen
                else None
            )
            if result is not None and seen is not None:
                save_grasps(result, folder, report, request.export)
                if request.execute:
                    top = request.top or int(result.params.get("top", 10))
                    execute_best(
                        world,
                        result,
                        top,
                        request.seed,
                        report,
                        target,
                        display,
                        executor=executor,
                        hints=pregrasp_hints(hierarchy, seen[0]),
                    )
                if request.render:
                    _render(world, result, folder, report, target, display)
        finally:
            executor.close()
        if seen is not None:
            grasps = (
                grasp_set(report.method, result, report.executed, drawn_opening(hierarchy))
                if result is not None
                else no_grasps(report.method, hierarchy)
            )
            _write_html(seen, grasps, folder, report, display)
    report.timings.update(display.timings)
    report.write(folder)
    return RunOutcome(report, result, folder)


def _read_intent(say: str | None) -> Intent | None:
    if not say:
        return None
    from gracelang.intent import read_intent

    intent = read_intent(say)
    if intent.task is None:
        raise GraceRuntimeError(f"could not read a task from {say!r}: {intent.reason}")
    return intent


def _intent_json(intent: Intent | None) -> dict[str, Any] | None:
    import json

    return None if intent is None else json.loads(intent.to_json())


def pick_target(scene: Scene, name: str | None, named_kind: str | None) -> str:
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


def run_folder(out: Path | None, rules: Path, source: str | Path) -> Path:
    """`out` (made if missing), else a new runs/STAMP-RULES-SOURCE folder, made."""
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        return out
    folder = new_run_folder(rules, source)
    folder.mkdir(parents=True)
    return folder


def new_run_folder(rules: Path, source: str | Path) -> Path:
    """`runs/STAMP-RULES-SOURCE` (with -2, -3, ... if taken); not created."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = Path("runs") / f"{stamp}-{rules.stem}-{Path(source).stem}"
    folder, k = base, 1
    while folder.exists():
        k += 1
        folder = base.with_name(f"{base.name}-{k}")
    return folder


def _perceive(
    world,
    request: RunRequest,
    report: RunReport,
    target: str,
    display: Display,
) -> tuple[Context, SceneCloud] | None:
    """The criteria's context and the labelled cloud for report.html; None if nothing is seen."""
    from gracelang import sim

    try:
        with display.stage("perception", f"perceiving {target}"):
            cameras = partial(display.progress, "  cameras")
            perception = sim.perceive(world, seed=request.seed, target=target, progress=cameras)
            context = perception.context(target, task=report.task)
            cloud = scene_cloud(perception, context, target)
    except GraceError as e:
        report.no_grasp_reason = f"perception of '{target}' failed: {e}"
        return None
    return context, cloud


def optimize_into_report(
    hierarchy: Hierarchy,
    context: Context,
    method: str | None,
    overrides: Mapping[str, Any],
    report: RunReport,
    display: Display,
) -> OptimizationResult | None:
    """Optimize as a job does: timed and shown; no candidate is `no grasp` in the report."""
    try:
        with display.stage("optimization", f"optimizing ({report.method})"):
            result = optimize(hierarchy, context, method, progress=display.iteration, **overrides)
    except SamplingError as e:
        report.no_grasp_reason = f"the sampler found no candidate: {e}"
        return None
    report.grasps_found = len(result)
    report.best_utility = float(result.utility[0])
    report.timings["sampling"] = result.timings["sampling"]
    return result


def save_grasps(
    result: OptimizationResult, folder: Path, report: RunReport, export: str | None = None
) -> None:
    """grasps.npz, and the same grasps in the `export` format (gracelang.io) beside it."""
    report.files["grasps"] = str(result.save_npz(folder / "grasps.npz"))
    if export:
        report.files[f"grasps ({export})"] = str(export_grasps(result, folder / "grasps", export))


def execute_best(
    world: World,
    result: OptimizationResult,
    top: int,
    seed: int,
    report: RunReport,
    target: str,
    display: Display,
    gate: bool = True,
    executor: Executor | None = None,
    hints: HintFn | None = None,
) -> None:
    """Execute the `top` best grasps whose first priority holds (all `top` if not `gate`, e.g.
    in another tool's order); none such is `no grasp`. `executor` may run them in worker
    processes (same outcomes); default: here, one after the other. `hints` gives each grasp's
    pre-grasp configuration as the criteria judged it (`arm_hints`)."""
    top_ones = range(min(top, len(result)))
    eligible = [i for i in top_ones if not gate or result.level_satisfied[i] >= 1]
    if not eligible:
        best = result.evaluation.level_probabilities[0, 0].item()
        report.no_grasp_reason = (
            f"no grasp satisfies priority 1 (best P = {best:.3g} ≤ 0.5; "
            f"see the p columns for the criterion that fails)"
        )
        return
    executor = executor or Executor(world.scene, world.seed)

    def done(n: int, outcome: TrialOutcome) -> None:
        i = eligible[n - 1]
        report.executed.append(
            ExecutedGrasp(
                i + 1,
                float(result.utility[i]),
                outcome.success,
                outcome.category,
                outcome.detail,
                sum(outcome.timings.values()),
            )
        )
        display.trial(n, len(eligible), outcome.category)

    with display.stage("execution", f"executing {len(eligible)} grasps"):
        grasps = [result.grasps[i].numpy() for i in eligible]
        arms = hints(result.grasps[eligible]) if hints is not None else None
        executor.run(world, grasps, target, [seed + i for i in eligible], done, arms)


def _write_html(
    seen: tuple[Context, SceneCloud],
    grasps: GraspSet,
    folder: Path,
    report: RunReport,
    display: Display,
) -> None:
    context, cloud = seen
    with display.stage("report", "writing report.html"):
        path = write_run_html(folder, report, grasps, cloud, context.T_world_base)
    report.files["html"] = str(path)


def _render(
    world,
    result: OptimizationResult,
    folder: Path,
    report: RunReport,
    target: str,
    display: Display,
) -> None:
    from gracelang import sim

    with display.stage("render", "rendering grasps"):
        png = sim.render_scene_png(
            world, folder / "grasps.png", result.grasps.numpy(), result.utility, target=target
        )
    report.files["picture"] = str(png)
