"""The sensor job: `gracec RULES --cloud FILE` or `--depth D --intrinsics K`; no simulator.

Reads the cloud, builds the Context (cloud_target.py), optimizes, and writes the run folder as
the scene run does: `grasps.npz` (world frame, plus the cloud's frame and the robot base's),
`report.json` and `grasps.png`. Nothing is executed. The folder is written under a temporary
name and renamed at the end, so a failure never leaves half a run folder.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.compiler import compile_file
from gracelang.io.clouds import SensorInputError
from gracelang.optim import OptimizationResult, resolve_params
from gracelang.runner.cloud_picture import cloud_picture
from gracelang.runner.cloud_target import SensorInput, SensorScene, sensor_context
from gracelang.runner.display import Display
from gracelang.runner.job import (
    RunOutcome,
    _intent_json,
    _read_intent,
    new_run_folder,
    optimize_into_report,
)
from gracelang.runner.report import RunReport

__all__ = ["CloudRequest", "SensorInputError", "run_cloud_job"]


@dataclass(frozen=True)
class CloudRequest:
    """A sensor run: the rules, the sensor input and the optimizer settings."""

    rules: Path
    sensor: SensorInput
    say: str | None = None
    method: str | None = None
    overrides: dict[str, Any] = field(default_factory=dict)
    out: Path | None = None
    render: bool = True

    @property
    def seed(self) -> int:
        return int(self.overrides.get("seed") or 0)


def run_cloud_job(request: CloudRequest, display: Display | None = None) -> RunOutcome:
    """Perceive from the files, optimize and write the run folder (renamed into place)."""
    display = display or Display()
    hierarchy = compile_file(request.rules)
    intent = _read_intent(request.say)
    method, params = resolve_params(hierarchy, request.method, request.overrides)
    sensor = request.sensor
    with display.stage("perception", f"reading {sensor.source.name}"):
        seen = sensor_context(sensor, intent.task if intent else None, request.seed)
    report = RunReport(
        str(request.rules),
        hierarchy.spec_hash,
        str(sensor.source),
        seen.selection,
        request.seed,
        method,
        dict(params),
        intent.task if intent else None,
        _intent_json(intent),
        list(hierarchy.criterion_names),
        sensor=_sensor_json(sensor, seen),
    )
    final = request.out or new_run_folder(request.rules, sensor.source)
    partial = final.with_name(f".{final.name}.partial")
    shutil.rmtree(partial, ignore_errors=True)
    partial.mkdir(parents=True)
    try:
        result = optimize_into_report(
            hierarchy, seen.context, request.method, request.overrides, report, display
        )
        if result is not None:
            _save(result, seen, sensor, partial, final, report)
            if request.render:
                with display.stage("render", "drawing grasps on the cloud"):
                    png = cloud_picture(
                        partial / "grasps.png",
                        seen.points_world,
                        seen.target_mask,
                        result.grasps.detach().numpy(),
                        result.utility,
                        _viewpoint(seen, sensor),
                        seen.colors,
                    )
                report.files["picture"] = str(final / png.name)
        report.timings.update(display.timings)
        report.files["report"] = str(final / "report.json")
        (partial / "report.json").write_text(report.to_json() + "\n", encoding="utf-8")
        if final.exists():
            shutil.rmtree(final)
        partial.rename(final)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    return RunOutcome(report, result, final)


def _save(
    result: OptimizationResult,
    seen: SensorScene,
    sensor: SensorInput,
    partial: Path,
    final: Path,
    report: RunReport,
) -> None:
    """grasps.npz: `transforms` (world), `T_cloud_grasp`, `T_base_grasp` (R, 4, 4) and frames."""
    path = result.save_npz(partial / "grasps.npz")
    T_world_grasp = result.grasps.detach().numpy()
    with np.load(path) as data:
        arrays = dict(data)
    arrays["T_cloud_grasp"] = np.linalg.inv(sensor.T_world_camera) @ T_world_grasp
    arrays["T_base_grasp"] = np.linalg.inv(sensor.T_world_base) @ T_world_grasp
    arrays["T_world_cloud"] = sensor.T_world_camera
    arrays["T_world_base"] = sensor.T_world_base
    np.savez_compressed(path, **arrays)
    report.files["grasps"] = str(final / path.name)


def _viewpoint(seen: SensorScene, sensor: SensorInput) -> np.ndarray:
    """The camera if known, else above the target on the robot's side."""
    if sensor.camera_known:
        return sensor.T_world_camera[:3, 3]
    centre = seen.points_world[seen.target_mask].mean(axis=0)
    toward = sensor.T_world_base[:3, 3] - centre
    toward -= (toward @ seen.plane[:3]) * seen.plane[:3]
    toward /= max(np.linalg.norm(toward), 1e-9)
    return centre + 0.5 * seen.plane[:3] + 0.5 * toward


def _sensor_json(sensor: SensorInput, seen: SensorScene) -> dict[str, Any]:
    return {
        "input": str(sensor.source),
        "kind": "cloud" if sensor.cloud is not None else "depth",
        "points_read": seen.raw_points,
        "points_kept": len(seen.points_world),
        "target_points": int(seen.target_mask.sum()),
        "target": seen.selection,
        "plane": [float(v) for v in seen.plane],
        "T_world_cloud": sensor.T_world_camera.tolist(),
        "T_world_base": sensor.T_world_base.tolist(),
        "executed": False,
    }
