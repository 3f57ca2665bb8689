"""One trial: build the world, perceive the target, optimize, execute the best grasps; one row.

A trial is the runner's main job (`gracelang.runner.run_job`) with a hierarchy derived for the
experiment, quiet, and its report turned into a `TrialRow`. `run_trial` never raises: whatever
goes wrong becomes a row with `status = "failed"` and the error, so a sweep never loses a trial.
A trial of an `engines` experiment then judges each executed grasp again by the floating hand
of every physics engine, on the target alone (`EngineRecord`, gracelang.runner.engines_judge).
"""

from __future__ import annotations

import json
import os
import socket
import time
import traceback
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gracelang.experiments.grid import TrialSpec
from gracelang.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from gracelang.runner.engines_judge import EngineJudgement

OK, FAILED = "ok", "failed"
NOT_EXECUTED = "no_grasp"  # ranked in the top k, but its first priority does not hold


@dataclass(frozen=True)
class EngineRecord:
    """One executed grasp judged by the floating hand of one engine, on the target alone
    (gracelang.runner.engines_judge): held, firm and the grip's measurements."""

    engine: str  # gracelang.sim.engines.ENGINES
    success: bool  # held through the shake
    firm: bool
    category: str
    detail: str
    rise: float | None = None
    rotation: float | None = None  # [rad]
    slip: float | None = None  # [m]
    failures: tuple[str, ...] = ()  # the grip's measurements past their threshold


@dataclass(frozen=True)
class GraspRecord:
    """One of the top-k grasps of a trial: what the hierarchy said and what the simulator did."""

    rank: int  # 1 = highest utility
    utility: float
    probabilities: dict[str, float]
    level_satisfied: int
    executed: bool
    success: bool
    category: str  # gracelang.sim.CATEGORIES
    detail: str
    seconds: float  # [s] simulated trial wall time
    T_world_grasp: list[list[float]]  # (4, 4)
    firm: bool = False  # a success whose grip stayed firm (gracelang.sim.grip)
    rise: float | None = None  # the grip's measurements, as in report.json
    rotation: float | None = None  # [rad]
    slip: float | None = None  # [m]
    engines: tuple[EngineRecord, ...] = ()  # the floating hand's verdicts (`engines` trials)
    disagreement: str | None = None  # why those verdicts differ (None: they agree)
    pad_depth: float | None = None  # [m] the object between the pads, from the fingertips


@dataclass(frozen=True)
class TrialRow:
    """The results-file row of one trial (one run: optimize once, execute the top `top`)."""

    key: str
    experiment: str
    method: str  # the method's label, e.g. "GRaCE-50"
    optimizer: str
    scene: str
    target: str
    seed: int
    top: int
    status: str = OK  # ok | failed (the trial itself crashed)
    error: str | None = None
    rules: str = ""
    hierarchy: str = ""  # e.g. "S > E & C" as level names
    params: dict[str, Any] = field(default_factory=dict)  # resolved optimizer parameters
    no_grasp_reason: str | None = None
    grasps: tuple[GraspRecord, ...] = ()
    mean_probabilities: dict[str, float] = field(default_factory=dict)  # over returned grasps
    initial_mean_probabilities: dict[str, float] = field(default_factory=dict)  # over q0 samples
    best_utility: float | None = None
    timings: dict[str, float] = field(default_factory=dict)  # [s] world, perception, optimize..
    attempts: int = 1
    worker: str = ""
    folder: str | None = None
    robot: str = DEFAULT_ROBOT  # what the trial modelled and executed with (`TrialSpec.robot`)

    @property
    def successes(self) -> int:
        return sum(g.success for g in self.grasps)

    @property
    def firm_successes(self) -> int:
        return sum(g.firm for g in self.grasps)

    @property
    def top1(self) -> bool:
        return bool(self.grasps) and self.grasps[0].success

    @property
    def optimize_seconds(self) -> float | None:
        """[s] sampling plus optimization: the cost a method pays to return its grasps."""
        return self.timings.get("optimize")

    def to_json(self) -> str:
        return json.dumps(asdict(self), default=float, separators=(",", ":"))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrialRow:
        grasps = tuple(_grasp_record(g) for g in data.get("grasps", ()))
        return cls(**{**data, "grasps": grasps})


def _grasp_record(data: dict[str, Any]) -> GraspRecord:
    engines = tuple(
        EngineRecord(**{**e, "failures": tuple(e.get("failures", ()))})
        for e in data.get("engines", ())
    )
    return GraspRecord(**{**data, "engines": engines})


def prepare_worker() -> None:
    """One torch thread per worker process, so that N workers use N cores and not N²."""
    import torch

    torch.set_num_threads(1)


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def failed_row(spec: TrialSpec, error: str, attempts: int = 1) -> TrialRow:
    """The row of a trial that could not run (its task raised or its worker died)."""
    return replace(_blank(spec), status=FAILED, error=error, attempts=attempts)


def _blank(spec: TrialSpec) -> TrialRow:
    m = spec.method
    return TrialRow(
        spec.key,
        spec.experiment,
        m.label,
        m.optimizer,
        spec.scene,
        spec.target,
        spec.seed,
        spec.top,
        rules=spec.rules_path,
        worker=worker_name(),
        robot=spec.robot,
    )


def run_trial(spec: TrialSpec, out: str | None = None) -> TrialRow:
    """Run `spec`; its run folder (grasps.npz, report.json) goes under `out/runs/` if given."""
    start, cpu = time.perf_counter(), time.process_time()
    try:
        row = _run(spec, out)
    except Exception as e:  # a trial must never take the sweep down
        tail = "".join(traceback.format_exception(e)[-3:]).strip()
        row = failed_row(spec, f"{type(e).__name__}: {e}\n{tail}")
    # the CPU time beside the wall time tells a loaded machine from a slow trial
    timings = {
        **row.timings,
        "trial": time.perf_counter() - start,
        "trial_cpu": time.process_time() - cpu,
    }
    return replace(row, timings=timings)


def _run(spec: TrialSpec, out: str | None) -> TrialRow:
    from gracelang.experiments.hierarchies import load_hierarchy
    from gracelang.runner import Display, RunRequest, run_job

    hierarchy = load_hierarchy(spec.rules_path, spec.drop)
    folder = Path(out) / "runs" / safe_name(spec.key) if out else None
    request = RunRequest(
        rules=Path(spec.rules_path),
        scene=spec.scene,
        target=spec.target,
        method=spec.method.optimizer,
        overrides={**spec.method.params, "seed": spec.seed},
        top=spec.top,
        out=folder,
        render=False,
        robot=spec.robot,
    )
    if folder is None:  # run_job needs a folder; a temporary one when the caller keeps none
        import tempfile

        with tempfile.TemporaryDirectory(prefix="gracelang_trial_") as tmp:
            outcome = run_job(replace(request, out=Path(tmp)), Display(quiet=True), hierarchy)
    else:
        outcome = run_job(request, Display(quiet=True), hierarchy)
    row = _row(spec, hierarchy, outcome, str(folder) if folder else None)
    if spec.engines and outcome.T_world_target is not None:
        row = _judged_in_engines(spec, row, outcome.T_world_target)
    return row


def _judged_in_engines(spec: TrialSpec, row: TrialRow, T_world_target: Any) -> TrialRow:
    """`row` with each executed grasp judged by the floating hand of every engine."""
    import numpy as np

    from gracelang.runner.engines_judge import judge_in_engines

    start = time.perf_counter()
    executed = [g for g in row.grasps if g.executed]
    judged = judge_in_engines(
        spec.scene,
        spec.target,
        T_world_target,
        [np.asarray(g.T_world_grasp) for g in executed],
        spec.robot,
    )
    verdicts = {
        g.rank: replace(g, engines=_engine_records(j), disagreement=j.cause, pad_depth=j.depth)
        for g, j in zip(executed, judged, strict=True)
    }
    grasps = tuple(verdicts.get(g.rank, g) for g in row.grasps)
    timings = {**row.timings, "engines": time.perf_counter() - start}
    return replace(row, grasps=grasps, timings=timings)


def _engine_records(judged: EngineJudgement) -> tuple[EngineRecord, ...]:
    records = []
    for engine, o in zip(judged.engines, judged.outcomes, strict=True):
        record = EngineRecord(engine, o.success, o.firm, o.category, o.detail)
        if o.grip is not None:
            g = o.grip
            record = replace(
                record, rise=g.rise, rotation=g.rotation, slip=g.slip, failures=tuple(g.failures())
            )
        records.append(record)
    return tuple(records)


def _row(spec: TrialSpec, hierarchy: Any, outcome: Any, folder: str | None) -> TrialRow:
    report, result = outcome.report, outcome.result
    levels = " > ".join(" & ".join(level.names) for level in hierarchy.spec.levels)
    row = replace(
        _blank(spec),
        hierarchy=levels,
        params={k: v for k, v in report.params.items()},
        no_grasp_reason=report.no_grasp_reason,
        best_utility=report.best_utility,
        timings=dict(report.timings),
        folder=folder,
    )
    if result is None:
        return row
    timings = {**row.timings, "optimize": sum(result.timings.values())}
    return replace(
        row,
        grasps=_grasps(result, report, spec.top),
        mean_probabilities=_means(result.evaluation.probabilities),
        initial_mean_probabilities=_means(result.initial.probabilities),
        timings=timings,
    )


def _grasps(result: Any, report: Any, top: int) -> tuple[GraspRecord, ...]:
    executed = {g.rank: g for g in report.executed}
    probabilities = result.probabilities  # name -> (R,)
    records = []
    for i in range(min(top, len(result))):
        g = executed.get(i + 1)
        records.append(
            GraspRecord(
                rank=i + 1,
                utility=float(result.utility[i]),
                probabilities={k: float(v[i]) for k, v in probabilities.items()},
                level_satisfied=int(result.level_satisfied[i]),
                executed=g is not None,
                success=bool(g and g.success),
                category=g.category if g else NOT_EXECUTED,
                detail=g.detail if g else "its first priority does not hold",
                seconds=float(g.seconds) if g else 0.0,
                T_world_grasp=result.grasps[i].tolist(),
                **_grip(g),
            )
        )
    return tuple(records)


def _grip(g: Any) -> dict[str, Any]:
    """A GraspRecord's firm-success fields from report.json's executed entry (or None)."""
    if g is None:
        return {}
    return {"firm": g.firm, "rise": g.rise, "rotation": g.rotation, "slip": g.slip}


def _means(probabilities: Any) -> dict[str, float]:
    return {k: float(v.detach().double().mean()) for k, v in probabilities.items()}


def safe_name(key: str) -> str:
    """A file-system-safe folder name for a trial key."""
    keep = "".join(c if c.isalnum() or c in "-_.=" else "_" for c in key)
    return keep.strip("_")
