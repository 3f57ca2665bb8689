"""An executed grasp's arm motion in the run folder: `trajectories/rank-NNN.json` (gracelang's
trajectory record) and `trajectories/rank-NNN-ros.yaml` (a ROS 2 JointTrajectory message);
docs/trajectories.md describes both."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from gracelang.artifacts.folder import RunFolder
from gracelang.artifacts.run_report import RunReport

if TYPE_CHECKING:
    from gracelang.sim.motion.trajectory import Trajectory


def save_trajectory(
    folder: RunFolder, report: RunReport, rank: int, trajectory: Trajectory
) -> Path:
    """Write the grasp of `rank`'s trajectory and its ROS export, listed in the report's files
    as `trajectory RANK` and `trajectory RANK (ros)`. Returns the JSON file's path."""
    stem = f"trajectories/rank-{rank:03d}"
    path = folder.path(f"{stem}.json")
    path.write_text(json.dumps(trajectory.to_json()) + "\n", encoding="utf-8")
    ros = folder.path(f"{stem}-ros.yaml")
    text = yaml.safe_dump(trajectory.joint_trajectory(), sort_keys=False, default_flow_style=None)
    ros.write_text(text, "utf-8")
    report.files[f"trajectory {rank}"] = folder.published(path)
    report.files[f"trajectory {rank} (ros)"] = folder.published(ros)
    return path
