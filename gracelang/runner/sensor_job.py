"""The sensor job: `gracec RULES --cloud FILE` or `--depth D --intrinsics K`; no simulator.

Reads the cloud into a Context (gracelang.sensor), optimizes, and writes the run folder as the
scene run does: `grasps.npz` (world frame, plus the cloud's frame and the robot base's),
`report.json` and `grasps.png`. Nothing is executed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.artifacts import RunFolder
from gracelang.artifacts.cloud_picture import cloud_picture
from gracelang.artifacts.grasp_files import save_grasps
from gracelang.compiler import compile_file
from gracelang.criteria.hand import context_hand
from gracelang.optim import OptimizationResult
from gracelang.report import MAX_GRASPS
from gracelang.runner import stages
from gracelang.runner.display import Display
from gracelang.runner.job import RunOutcome
from gracelang.runner.pipeline import Perceived, Run
from gracelang.sensor import SensorInput, SensorScene, sensor_context

__all__ = ["SensorRequest", "run_sensor_job"]


@dataclass(frozen=True)
class SensorRequest:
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


def run_sensor_job(request: SensorRequest, display: Display | None = None) -> RunOutcome:
    """Perceive from the files, optimize and publish the run folder."""
    display = display or Display()
    hierarchy = compile_file(request.rules)
    intent = stages.read_intent(request.say)
    sensor = request.sensor
    task = intent.task if intent else None
    with display.stage("perception", f"reading {sensor.source.name}"):
        seen = sensor_context(sensor, task, request.seed)
    report = stages.new_report(
        request.rules, hierarchy, str(sensor.source), seen.selection, request.seed,
        request.method, request.overrides, intent, sensor=_sensor_json(sensor, seen),
    )  # fmt: skip
    folder = RunFolder.create(request.out, request.rules, sensor.source)
    run = Run(folder, {"report.json": report}, display)
    with run:
        run.perceived = Perceived(seen.selection, seen.context)
        run.result = result = stages.optimize_grasps(
            display, report, hierarchy, seen.context, request.method, request.overrides
        )
        _save(result, seen, sensor, run)
        if request.render:
            n = min(len(result), MAX_GRASPS)
            with display.stage("render", f"drawing {n} grasps on the cloud"):
                png = cloud_picture(
                    folder.path("grasps.png"),
                    seen.points_world,
                    seen.target_mask,
                    result.grasps[:n].detach().numpy(),
                    result.utility[:n],
                    _viewpoint(seen, sensor),
                    seen.colors,
                    hand=context_hand(seen.context),
                )
            report.files["picture"] = folder.published(png)
    return RunOutcome(report, run.result, run.published or folder.final)


def _save(result: OptimizationResult, seen: SensorScene, sensor: SensorInput, run: Run) -> None:
    """grasps.npz: `transforms` (world), `T_cloud_grasp`, `T_base_grasp` (R, 4, 4) and frames."""
    T_world_grasp = result.grasps.detach().numpy()
    path = save_grasps(
        result,
        run.folder,
        run.report,
        T_cloud_grasp=np.linalg.inv(sensor.T_world_camera) @ T_world_grasp,
        T_base_grasp=np.linalg.inv(sensor.T_world_base) @ T_world_grasp,
    )
    with np.load(path) as data:
        arrays = dict(data)
    arrays["T_world_cloud"] = sensor.T_world_camera
    arrays["T_world_base"] = sensor.T_world_base
    np.savez_compressed(path, **arrays)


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
