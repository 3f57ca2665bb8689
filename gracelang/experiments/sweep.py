"""`run_experiment`: plan an experiment's trials, run those not yet recorded, write the outputs.

The output folder holds `results.jsonl` (one row per trial, appended as trials finish),
`grasps.csv` (one line per ranked grasp), `table.md` and the PNG plots, all rewritten from the
whole results file at the end, so a resumed sweep reports on every trial it has.
"""

from __future__ import annotations

import os
import platform
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from gracelang.errors import ParameterError
from gracelang.experiments.executors import execute
from gracelang.experiments.grid import Experiment, Method, TrialSpec, get_experiment
from gracelang.experiments.hierarchies import load_spec, resolve_rules
from gracelang.experiments.plots import plot_all
from gracelang.experiments.scenesets import expand_scenes
from gracelang.experiments.store import ResultStore, write_grasps_csv
from gracelang.experiments.tables import markdown
from gracelang.experiments.trial import FAILED, TrialRow
from gracelang.robots import DEFAULT_ROBOT
from gracelang.runner.display import Display

if TYPE_CHECKING:
    from gracelang.scenes import Scene

ALL_TARGETS = "all"  # --targets all: every target of every scene, as without --targets
ProgressFn = Callable[[int, int, TrialRow], None]  # (finished, total, row)


@dataclass
class ExperimentRun:
    """What a call of `run_experiment` did and where its outputs are."""

    experiment: Experiment
    folder: Path
    rows: list[TrialRow]  # every trial of the grid that has a row, in grid order
    ran: int  # trials run by this call
    resumed: int  # trials found already recorded
    seconds: float  # [s] wall time of this call's trials
    trial_seconds: float = 0.0  # [s] summed wall time of this call's trials, each alone
    files: dict[str, Path] = field(default_factory=dict)
    skipped_methods: list[str] = field(default_factory=list)

    @property
    def failed(self) -> int:
        return sum(r.status == FAILED for r in self.rows)

    @property
    def speedup(self) -> float | None:
        """Summed trial time / wall time of this call: the parallelism the workers achieved."""
        return self.trial_seconds / self.seconds if self.ran and self.seconds > 0 else None


def plan(
    experiment: Experiment,
    scenes: Sequence[str] | None = None,
    seeds: int | Sequence[int] | None = None,
    targets: Sequence[str] | None = None,
    rules: str | Path | None = None,
    rules_dir: str | Path | None = None,
    without: Sequence[str] = (),
    top: int | None = None,
    robot: str = DEFAULT_ROBOT,
) -> tuple[list[TrialSpec], list[str]]:
    """The trial specs of `experiment` and the methods that `without` left with no criterion.

    `scenes` may hold `builtin` and seed ranges (`gen-shelf:0-9`, see `scenesets`); `targets`
    restricts each scene's target objects (default or `["all"]`: all of `scene.targets`; a name
    that no scene has is an error); `rules` replaces every method's rules file; `without` removes
    criteria from every hierarchy that has them (e.g. `("stable",)` while stability is unavailable);
    `robot` is the robot every trial models and executes with.
    """
    from gracelang.scenes import load_scene

    seed_list = list(range(seeds)) if isinstance(seeds, int) else list(seeds or [])
    seed_list = seed_list or list(range(experiment.seeds))
    names = expand_scenes(scenes or experiment.scenes)
    loaded = {name: load_scene(name) for name in names}  # by the name trials load it with
    chosen = _targets(list(loaded.values()), targets)
    specs: list[TrialSpec] = []
    skipped: list[str] = []
    for method in experiment.methods:
        resolved = _resolve_method(method, rules, rules_dir, tuple(without))
        if resolved is None:
            skipped.append(method.label)
            continue
        path, drop, spec_hash = resolved
        for scene_name, scene in loaded.items():
            for target in [t for t in scene.targets if chosen is None or t in chosen]:
                for seed in seed_list:
                    specs.append(
                        TrialSpec(
                            experiment.name,
                            method,
                            path,
                            drop,
                            spec_hash,
                            scene_name,
                            target,
                            seed,
                            top or experiment.top,
                            robot,
                            experiment.engines,
                        )
                    )
    return specs, skipped


def _targets(scenes: Sequence[Scene], targets: Sequence[str] | None) -> set[str] | None:
    """The target names asked for (None: every target); a name no scene has is an error."""
    if not targets or list(targets) == [ALL_TARGETS]:
        return None
    offered = list(dict.fromkeys(t for scene in scenes for t in scene.targets))
    unknown = [t for t in targets if t not in offered]
    if unknown:
        raise ParameterError(
            "targets",
            "gracec bench",
            f"no scene of the sweep has the target {', '.join(map(repr, unknown))}; "
            f"their targets: {', '.join(offered)}",
            f"leave --targets out (or write '{ALL_TARGETS}') for every target of every scene",
        )
    return set(targets)


def _resolve_method(
    method: Method, rules: str | Path | None, rules_dir: str | Path | None, without: tuple
) -> tuple[str, tuple[str, ...], str] | None:
    path = str(resolve_rules(str(rules or method.rules), rules_dir))
    names = load_spec(path, ()).criterion_names
    drop = tuple(dict.fromkeys((*method.drop, *(w for w in without if w in names))))
    if set(names) <= set(drop):
        return None
    return path, drop, load_spec(path, drop).spec_hash


def run_experiment(
    experiment: str | Experiment,
    *,
    scenes: Sequence[str] | None = None,
    seeds: int | Sequence[int] | None = None,
    targets: Sequence[str] | None = None,
    workers: int = 1,
    ray: str | None = None,
    out: str | Path | None = None,
    progress: bool | ProgressFn = True,
    rules: str | Path | None = None,
    rules_dir: str | Path | None = None,
    without: Sequence[str] = (),
    methods: Sequence[str] | None = None,
    top: int | None = None,
    retry_failed: bool = False,
    command: str | None = None,
    robot: str = DEFAULT_ROBOT,
) -> ExperimentRun:
    """Run (or resume) an experiment and write its results, table and plots into `out`.

    Args:
        experiment: a name in `EXPERIMENTS` (samples, ablation, optimizer, priorities, steps)
            or an `Experiment`.
        scenes, targets: restrict the scenes and their target objects.
        seeds: N for seeds 0..N-1, or the seeds themselves; default the experiment's.
        workers: local processes (1 = in this process); with `ray`, CPUs of a local instance.
        ray: "local" to start a Ray instance here, or a cluster address ("auto", "ray://h:10001").
        out: the experiment folder (default `bench/<name>`, `bench/<name>-<robot>` for a robot
            other than the Panda); trials already in its results file are not run again
            (`retry_failed` reruns the failed ones).
        robot: the robot every trial models and executes with (a shipped name or a file).
        progress: True prints a line per finished trial on stderr; or a callback.
        rules, rules_dir, without: see `plan`. methods: run only these method labels.
        command: the command line, recorded in `table.md`.
    """
    exp = get_experiment(experiment) if isinstance(experiment, str) else experiment
    if methods:
        exp = exp.with_methods(methods)
    specs, skipped = plan(exp, scenes, seeds, targets, rules, rules_dir, without, top, robot)
    folder = Path(out) if out is not None else Path("bench") / _folder_name(exp.name, robot)
    store = ResultStore(folder)
    todo = set(store.pending([s.key for s in specs], retry_failed))
    pending = [s for s in specs if s.key in todo]
    report = _progress_fn(progress, len(pending))
    finished: list[TrialRow] = []

    def on_row(row: TrialRow) -> None:
        store.append(row)
        finished.append(row)
        report(len(finished), len(pending), row)

    start = time.perf_counter()
    execute(pending, on_row, str(folder), workers, ray)
    seconds = time.perf_counter() - start
    recorded = store.rows()
    rows = [recorded[s.key] for s in specs if s.key in recorded]
    trial_seconds = sum(r.timings.get("trial", 0.0) for r in finished)
    run = ExperimentRun(
        exp,
        folder,
        rows,
        len(finished),
        len(specs) - len(pending),
        seconds,
        trial_seconds,
        skipped_methods=skipped,
    )
    run.files = _write_outputs(run, without, workers, ray, command)
    return run


def _write_outputs(
    run: ExperimentRun, without: Sequence[str], workers: int, ray: str | None, command: str | None
) -> dict[str, Path]:
    folder = run.folder
    folder.mkdir(parents=True, exist_ok=True)
    files = {"results": folder / "results.jsonl"}
    files["grasps"] = write_grasps_csv(run.rows, folder / "grasps.csv")
    table = folder / "table.md"
    preamble = _preamble(run, without, workers, ray, command)
    table.write_text(markdown(run.experiment, run.rows, preamble), encoding="utf-8")
    files["table"] = table
    for path in plot_all(run.experiment, run.rows, folder):
        files[path.stem] = path
    return files


def _preamble(
    run: ExperimentRun, without: Sequence[str], workers: int, ray: str | None, command: str | None
) -> str:
    where = f"Ray ({ray})" if ray else f"{workers} local worker(s)"
    lines = [
        f"Command: `{command}`" if command else "",
        f"Machine: {platform.machine()}, {os.cpu_count()} cores, Python "
        f"{platform.python_version()}; {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.",
        f"Trials: {len(run.rows)} ({run.failed} failed); this call ran {run.ran} on {where} "
        f"in {run.seconds:.0f} s, {run.resumed} were already recorded.",
        f"All rows together: {sum(r.timings.get('trial', 0.0) for r in run.rows):.0f} s of "
        f"trials run alone, {sum(r.timings.get('optimize', 0.0) for r in run.rows):.0f} s of it "
        "optimizing.",
        f"Criteria removed from every hierarchy: {', '.join(without)}." if without else "",
        f"Methods left out (no criterion left): {', '.join(run.skipped_methods)}."
        if run.skipped_methods
        else "",
    ]
    return "\n".join(f"{line}  " for line in lines if line)


def _progress_fn(progress: bool | ProgressFn, total: int) -> ProgressFn:
    if callable(progress):
        return progress
    if not progress:
        return lambda done, total, row: None
    return ProgressPrinter(total)


class ProgressPrinter:
    """A line per finished trial (what it found, how long it took) and the sweep's progress bar
    with the time left, drawn by the run's `Display` (live on a terminal, tenths otherwise)."""

    def __init__(self, total: int, stream: TextIO | None = None) -> None:
        self.display = Display(stream)
        self.display.note(f"{total} trials to run")
        self.display.progress("trials", 0, total)

    def __call__(self, done: int, total: int, row: TrialRow) -> None:
        what = (
            f"FAILED after {row.attempts} attempts: {(row.error or '').splitlines()[0]}"
            if row.status == FAILED
            else f"{row.successes}/{row.top} succeeded ({row.firm_successes} firm), "
            f"optimize {row.optimize_seconds or 0:.1f} s{_engines_note(row)}"
        )
        self.display.note(
            f"[{done}/{total}] {row.method} {row.scene}/{row.target} seed {row.seed}: {what}; "
            f"trial {row.timings.get('trial', 0):.1f} s on {row.worker}"
        )
        self.display.progress("trials", done, total)


def _engines_note(row: TrialRow) -> str:
    """ ", engines agree on 9/10" for a row whose grasps the engines judged; else ""."""
    judged = [g for g in row.grasps if g.engines]
    if not judged:
        return ""
    return f", engines agree on {sum(g.disagreement is None for g in judged)}/{len(judged)}"


def _folder_name(experiment: str, robot: str) -> str:
    """`targets`, or `targets-ur5e_2f85` for another robot (a file: its stem), so that the
    tables of two robots are not mixed in one results file."""
    if robot == DEFAULT_ROBOT:
        return experiment
    return f"{experiment}-{Path(robot).stem}"
