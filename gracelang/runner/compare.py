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

from gracelang.compiler import compile_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.errors import GraceError, GraceRuntimeError
from gracelang.optim import OptimizationResult, drawn_count, optimize, resolve_params
from gracelang.runner.arm_hints import pregrasp_hints
from gracelang.runner.display import Display
from gracelang.runner.job import execute_best, pick_target, run_folder
from gracelang.runner.moves import Moves, grasp_moves
from gracelang.runner.report import RunReport
from gracelang.runner.tradeoff import Tradeoff, tradeoffs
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
    sides: tuple[Side, Side]
    moves: Moves
    folder: Path
    timings: dict[str, float] = field(default_factory=dict)  # [s] per stage
    files: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> str:
        from gracelang.runner.compare_text import comparison_dict

        return json.dumps(comparison_dict(self), indent=2, default=float)


def run_compare(request: CompareRequest, display: Display | None = None) -> Comparison:
    """Optimize under both hierarchies from the same samples; execute and render if asked."""
    from gracelang import sim

    display = display or Display()
    hierarchies = tuple(compile_file(path) for path in request.rules)
    scene = sim.load_scene(request.scene)
    target = pick_target(scene, request.target, None)
    folder = run_folder(request.out, request.rules[0], request.scene)
    with display.stage("world", f"building {scene.name}"):
        world = sim.build_world(scene, seed=request.seed)
    with world:
        context = _perceive(world, target, request.seed, display)
        _, params = resolve_params(hierarchies[0], request.method, request.overrides)
        samples = _sample(context, drawn_count(params), request.seed, display)  # with the pool
        a, b = (
            _side(label, h, path, request, scene.name, target, context, samples, display)
            for label, h, path in zip(LABELS, hierarchies, request.rules, strict=True)
        )
        sides = (a, b)
        for side in sides:
            side_folder = folder / side.label.lower()
            side_folder.mkdir(parents=True, exist_ok=True)
            side.report.files["grasps"] = str(side.result.save_npz(side_folder / "grasps.npz"))
            if request.execute:
                _execute(world, side, request, target, display, context)
        comparison = Comparison(
            request,
            scene.name,
            target,
            sides,
            grasp_moves(*_top_grasps(sides, request.top)),
            folder,
        )
        if request.render:
            with display.stage("render", "rendering both sets of grasps"):
                comparison.files["picture"] = str(_render(world, comparison))
    comparison.timings = dict(display.timings)
    for side in sides:
        side.report.timings = _own_timings(comparison.timings, side.label)
        side.report.write(folder / side.label.lower())
    path = folder / "compare.json"
    comparison.files["json"] = str(path)
    path.write_text(comparison.to_json() + "\n", encoding="utf-8")
    return comparison


def _own_timings(timings: dict[str, float], label: str) -> dict[str, float]:
    """The shared stages and this side's own ("optimization A" -> "optimization")."""
    others = [f" {other}" for other in LABELS if other != label]
    return {
        name.removesuffix(f" {label}"): seconds
        for name, seconds in timings.items()
        if not any(name.endswith(o) for o in others)
    }


def _perceive(world: Any, target: str, seed: int, display: Display) -> Any:
    from gracelang import sim

    try:
        with display.stage("perception", f"perceiving {target}"):
            return sim.perceive(world, seed=seed, target=target).context(target)
    except GraceError as e:
        raise GraceRuntimeError(f"perception of '{target}' failed: {e}") from e


def _sample(context: Any, n: int, seed: int, display: Display) -> Any:
    try:
        with display.stage("sampling", f"sampling {n} grasps (seed {seed})"):
            return AntipodalSampler().sample(context.object, n, seed)
    except SamplingError as e:
        raise GraceRuntimeError(f"the sampler found no candidate: {e}") from e


def _side(
    label: str,
    hierarchy: Hierarchy,
    rules: Path,
    request: CompareRequest,
    scene: str,
    target: str,
    context: Any,
    samples: Any,
    display: Display,
) -> Side:
    from gracelang.criteria.intention import grasped_part

    method, params = resolve_params(hierarchy, request.method, request.overrides)
    report = RunReport(
        str(rules),
        hierarchy.spec_hash,
        scene,
        target,
        request.seed,
        method,
        dict(params),
        criteria=list(hierarchy.criterion_names),
    )
    fresh = replace(context, cache={})  # no warm starts carried over from the other side
    with display.stage(f"optimization {label}", f"optimizing {label} ({rules.name}, {method})"):
        result = optimize(
            hierarchy,
            fresh,
            request.method,
            initial=samples,
            progress=display.iteration,
            **request.overrides,
        )
    report.grasps_found = len(result)
    report.best_utility = float(result.utility[0])
    n = min(request.top, len(result))
    labelled = n and context.object.part_labels is not None and context.object.part_names
    parts: list[str | None] = (
        grasped_part(result.grasps[:n], context.object) if labelled else [None] * n
    )
    return Side(label, hierarchy, report, result, parts, tradeoffs(result))


def _execute(
    world: Any,
    side: Side,
    request: CompareRequest,
    target: str,
    display: Display,
    context: Any,
) -> None:
    top = request.top or int(side.result.params.get("top", 10))
    hints = pregrasp_hints(side.hierarchy, replace(context, cache={}))
    execute_best(world, side.result, top, request.seed, side.report, target, display, hints=hints)
    if "execution" in display.timings:
        display.timings[f"execution {side.label}"] = display.timings.pop("execution")


def _top_grasps(sides: tuple[Side, Side], k: int) -> tuple[np.ndarray, np.ndarray]:
    a, b = sides
    return a.result.grasps[: a.top(k)].numpy(), b.result.grasps[: b.top(k)].numpy()


def _render(world: Any, comparison: Comparison) -> Path:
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
        comparison.folder / "compare.png",
        np.concatenate(grasps),
        np.concatenate(scores),
        view_camera(world, comparison.target, elevation=1.1),  # steep: over fixtures in front
        f"{comparison.scene}: '{comparison.target}', top {k} of A and B",
        colors=colors,
        legend=legend,
    )
