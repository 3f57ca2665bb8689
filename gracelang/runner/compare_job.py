"""`gracec compare A.grace B.grace --scene ...`: one world, one set of samples, two hierarchies.

What-if edits of a rule file need everything but the hierarchy held fixed: the world is built
and perceived once, the sampler draws once (same seed), and both hierarchies start their
optimization from those grasps with the same seed and parameters. Each side is then a run of
its own (`a/` and `b/`: grasps.npz, report.json), executed in the same world with `--execute`;
`compare.json` and `compare.png` (both sets, one colour each) hold the comparison.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.artifacts import RunFolder, RunReport
from gracelang.artifacts.grasp_files import save_grasps
from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.explanation.moves import Moves, grasp_moves
from gracelang.explanation.tradeoff import Tradeoff, tradeoffs
from gracelang.optim import OptimizationResult, drawn_count, resolve_params
from gracelang.robots import DEFAULT_ROBOT
from gracelang.runner import stages
from gracelang.runner.arm_hints import pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.pipeline import NoGrasp, Run
from gracelang.sampling import AntipodalSampler, SamplingError

LABELS = ("A", "B")
COLORS = {"A": "tab:blue", "B": "tab:orange"}


@dataclass(frozen=True)
class CompareRequest:
    rules: tuple[Path, Path]
    scene: str  # built-in name or path of a scene file
    target: str | None = None  # default: the scene's target
    method: str | None = None  # default: A's optimize block, else grace
    overrides: dict[str, Any] = field(default_factory=dict)  # samples, steps, seed, ...
    top: int = 10  # grasps shown, compared and executed per side
    execute: bool = True
    out: Path | None = None  # default: a new folder under runs/
    render: bool = True
    robot: str = DEFAULT_ROBOT  # the robot the criteria model: a shipped name or a description file

    @property
    def seed(self) -> int:
        return int(self.overrides.get("seed") or 0)


@dataclass
class Side:
    """One hierarchy's run inside the comparison."""

    label: str  # "A" or "B"
    hierarchy: Hierarchy
    report: RunReport
    result: OptimizationResult
    parts: list[str | None]  # the part each of the top grasps holds
    tradeoffs: list[Tradeoff]

    @property
    def levels(self) -> str:
        return " > ".join(" & ".join(level.names) for level in self.hierarchy.spec.levels)

    def top(self, k: int) -> int:
        return min(k, len(self.result))

    def mean_top(self, k: int) -> dict[str, float]:
        """Mean probability of each criterion over the top `k` grasps."""
        n = self.top(k)
        return {c: float(np.mean(p[:n])) for c, p in self.result.probabilities.items()}


@dataclass
class Comparison:
    request: CompareRequest
    scene: str
    target: str
    sides: tuple[Side, ...]  # A and B; empty when nothing was perceived or sampled
    moves: Moves | None
    folder: Path
    timings: dict[str, float] = field(default_factory=dict)  # [s] per stage
    files: dict[str, str] = field(default_factory=dict)
    no_grasp_reason: str | None = None  # why there are no sides

    def to_json(self) -> str:
        from gracelang.explanation.compare_text import comparison_dict

        return json.dumps(comparison_dict(self), indent=2, default=float)


def run_compare(request: CompareRequest, display: Display | None = None) -> Comparison:
    """Optimize under both hierarchies from the same samples; execute and render if asked."""
    from gracelang import sim

    hierarchies = tuple(compile_file(path) for path in request.rules)
    scene = sim.load_scene(request.scene)
    target = stages.pick_target(scene, request.target)
    reports = {
        f"{label.lower()}/report.json": stages.new_report(
            path, h, scene.name, target, request.seed, request.method, request.overrides
        )
        for label, h, path in zip(LABELS, hierarchies, request.rules, strict=True)
    }
    folder = RunFolder.create(request.out, request.rules[0], request.scene)
    run = Run(folder, reports, display, timings=_own_timings)
    comparison = Comparison(request, scene.name, target, (), None, folder.final)
    run.at_close(lambda: _write_json(run, comparison))
    with run:
        with run.display.stage("world", f"building {scene.name}"):
            world = sim.build_world(scene, seed=request.seed, robot=request.robot)
        with world:
            context = stages.perceive_scene(
                run.display, world, target, request.seed, robot=request.robot
            ).context
            _, params = resolve_params(hierarchies[0], request.method, request.overrides)
            samples = _sample(run, context, drawn_count(params), request.seed)  # with the pool
            comparison.sides = tuple(
                _side(run, label, h, report, request, context, samples)
                for label, h, report in zip(LABELS, hierarchies, reports.values(), strict=True)
            )
            for side in comparison.sides:
                save_grasps(side.result, folder, side.report, f"{side.label.lower()}/grasps")
                if request.execute:
                    _execute(run, world, side, request, target, context)
            comparison.moves = grasp_moves(*_top_grasps(comparison.sides, request.top))
            if request.render:
                with run.display.stage("render", "rendering both sets of grasps"):
                    comparison.files["picture"] = folder.published(
                        _render(world, comparison, folder.path("compare.png"))
                    )
    comparison.folder = run.published or folder.final
    return comparison


def _write_json(run: Run, comparison: Comparison) -> None:
    comparison.timings = dict(run.display.timings)
    if not comparison.sides:
        comparison.no_grasp_reason = next(iter(run.reports.values())).no_grasp_reason
    path = run.folder.path("compare.json")
    comparison.files["json"] = run.folder.published(path)
    path.write_text(comparison.to_json() + "\n", encoding="utf-8")


def _own_timings(name: str, timings: dict[str, float]) -> dict[str, float]:
    """The shared stages and this side's own ("optimization A" -> "optimization")."""
    label = name.split("/")[0].upper()
    others = [f" {other}" for other in LABELS if other != label]
    return {
        stage.removesuffix(f" {label}"): seconds
        for stage, seconds in timings.items()
        if not any(stage.endswith(o) for o in others)
    }


def _sample(run: Run, context: Any, n: int, seed: int) -> Any:
    try:
        with run.display.stage("sampling", f"sampling {n} grasps (seed {seed})"):
            sampler = AntipodalSampler.for_robot(context.robot_description)
            return sampler.sample(context.object, n, seed)
    except SamplingError as e:
        raise NoGrasp(f"the sampler found no candidate: {e}") from e


def _side(
    run: Run,
    label: str,
    hierarchy: Hierarchy,
    report: RunReport,
    request: CompareRequest,
    context: Any,
    samples: Any,
) -> Side:
    from gracelang.criteria.hand import context_hand
    from gracelang.criteria.intention import grasped_part

    fresh = replace(context, cache={})  # no warm starts carried over from the other side
    hierarchy = stages.specialize(hierarchy, context, report)
    result = stages.optimize_grasps(
        run.display, report, hierarchy, fresh, request.method, request.overrides,
        stage=f"optimization {label}",
        label=f"optimizing {label} ({Path(report.rules).name}, {report.method})",
        initial=samples,
    )  # fmt: skip
    n = min(request.top, len(result))
    labelled = n and context.object.part_labels is not None and context.object.part_names
    region = context_hand(context).finger_region()
    parts: list[str | None] = (
        grasped_part(result.grasps[:n], context.object, region=region) if labelled else [None] * n
    )
    return Side(label, hierarchy, report, result, parts, tradeoffs(result))


def _execute(
    run: Run, world: Any, side: Side, request: CompareRequest, target: str, context: Any
) -> None:
    top = request.top or int(side.result.params.get("top", 10))
    hints = pregrasp_hints(side.hierarchy, replace(context, cache={}))
    try:
        indices = stages.eligible_grasps(side.result, top, side.report, hierarchy=side.hierarchy)
    except NoGrasp as e:  # this side has nothing to execute; the other side may
        side.report.no_grasp_reason = str(e)
        return
    stages.execute_grasps(
        run.display, side.report, world, side.result, indices, request.seed, target,
        hints=hints, stage=f"execution {side.label}",
    )  # fmt: skip


def _top_grasps(sides: tuple[Side, ...], k: int) -> tuple[np.ndarray, np.ndarray]:
    a, b = sides
    return a.result.grasps[: a.top(k)].numpy(), b.result.grasps[: b.top(k)].numpy()


def _render(world: Any, comparison: Comparison, png: Path) -> Path:
    from gracelang.sim.render import render_world_png, view_camera

    k = comparison.request.top
    grasps, colors, scores = [], [], []
    for side in comparison.sides:
        n = side.top(k)
        grasps.append(side.result.grasps[:n].numpy())
        colors += [COLORS[side.label]] * n
        scores.append(side.result.utility[:n])
    legend = {
        f"{s.label}: {Path(s.report.rules).name} ({s.levels})": COLORS[s.label]
        for s in comparison.sides
    }
    return render_world_png(
        world,
        png,
        np.concatenate(grasps),
        np.concatenate(scores),
        view_camera(world, comparison.target, elevation=1.1),  # steep: over fixtures in front
        f"{comparison.scene}: '{comparison.target}', top {k} of A and B",
        colors=colors,
        legend=legend,
    )
