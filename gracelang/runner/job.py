"""The main job: compile, read the intent, perceive, optimize, execute, report.

This is the one place that joins the simulated world and the optimizer (DESIGN.md §2: `sim`
never imports `optim`); everything it calls is also usable on its own.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.optim import OptimizationResult, optimize, resolve_params
from gracelang.runner.display import Display
from gracelang.runner.report import ExecutedGrasp, RunReport
from gracelang.runner.request import RunRequest
from gracelang.sampling import SamplingError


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
    folder = run_folder(request)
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
    with display.stage("world", f"building {scene.name}"):
        world = sim.build_world(scene, seed=request.seed)
    with world:
        result = _perceive_and_optimize(world, hierarchy, request, report, target, display)
        if result is not None:
            _save_grasps(result, folder, report)
            if request.execute:
                execute_top(world, result, request, report, target, display)
            if request.render:
                _render(world, result, folder, report, target, display)
    report.timings.update(display.timings)
    report.write(folder)
    return RunOutcome(report, result, folder)


def _read_intent(say: str | None):  # type: ignore[no-untyped-def]
    if not say:
        return None
    from gracelang.intent import read_intent

    intent = read_intent(say)
    if intent.task is None:
        raise GraceRuntimeError(f"could not read a task from {say!r}: {intent.reason}")
    return intent


def _intent_json(intent) -> dict | None:  # type: ignore[no-untyped-def]
    import json

    return None if intent is None else json.loads(intent.to_json())


def pick_target(scene, name: str | None, named_kind: str | None) -> str:  # type: ignore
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


def run_folder(request: RunRequest) -> Path:
    if request.out is not None:
        request.out.mkdir(parents=True, exist_ok=True)
        return request.out
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = Path("runs") / f"{stamp}-{request.rules.stem}-{Path(request.scene).stem}"
    folder, k = base, 1
    while folder.exists():
        k += 1
        folder = base.with_name(f"{base.name}-{k}")
    folder.mkdir(parents=True)
    return folder


def _perceive_and_optimize(
    world,
    hierarchy: Hierarchy,
    request: RunRequest,  # type: ignore
    report: RunReport,
    target: str,
    display: Display,
) -> OptimizationResult | None:
    from gracelang import sim

    try:
        with display.stage("perception", f"perceiving {target}"):
            context = sim.perceive(world, seed=request.seed, target=target).context(
                target, task=report.task
            )
    except GraceError as e:
        report.no_grasp_reason = f"perception of '{target}' failed: {e}"
        return None
    try:
        with display.stage("optimization", f"optimizing ({report.method})"):
            result = optimize(
                hierarchy, context, request.method, progress=display.iteration, **request.overrides
            )
    except SamplingError as e:
        report.no_grasp_reason = f"the sampler found no candidate: {e}"
        return None
    report.grasps_found = len(result)
    report.best_utility = float(result.utility[0])
    report.timings["sampling"] = result.timings["sampling"]
    return result


def _save_grasps(result: OptimizationResult, folder: Path, report: RunReport) -> None:
    report.files["grasps"] = str(result.save_npz(folder / "grasps.npz"))


def execute_top(
    world,
    result: OptimizationResult,
    request: RunRequest,  # type: ignore
    report: RunReport,
    target: str,
    display: Display,
) -> None:
    """Execute the best grasps whose first priority holds; none such is `no grasp`."""
    from gracelang import sim

    top = request.top or int(result.params.get("top", 10))  # type: ignore[arg-type]
    eligible = [i for i in range(min(top, len(result))) if result.level_satisfied[i] >= 1]
    if not eligible:
        best = result.evaluation.level_probabilities[0, 0].item()
        report.no_grasp_reason = (
            f"no grasp satisfies priority 1 (best P = {best:.3g} ≤ 0.5; "
            f"see the p columns for the criterion that fails)"
        )
        return
    with display.stage("execution", f"executing {len(eligible)} grasps"):
        for n, i in enumerate(eligible, start=1):
            outcome = sim.execute_grasp(
                world, result.grasps[i].numpy(), target, seed=request.seed + i
            )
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


def _render(
    world,
    result: OptimizationResult,
    folder: Path,
    report: RunReport,  # type: ignore
    target: str,
    display: Display,
) -> None:
    from gracelang import sim

    with display.stage("render", "rendering grasps"):
        png = sim.render_scene_png(
            world, folder / "grasps.png", result.grasps.numpy(), result.utility, target=target
        )
    report.files["picture"] = str(png)
