"""The run summary names what a run wrote, its trajectories as one entry for their folder."""

from __future__ import annotations

import os

from gracelang.explanation.summary import written


def test_the_trajectories_are_one_entry_in_the_files_written() -> None:
    files = {
        "grasps": "run/grasps.npz",
        "trajectory 1": "run/trajectories/rank-001.json",
        "trajectory 1 (ros)": "run/trajectories/rank-001-ros.yaml",
        "trajectory 2": "run/trajectories/rank-002.json",
        "trajectory 2 (ros)": "run/trajectories/rank-002-ros.yaml",
        "report": "run/report.json",
    }
    assert written(files) == [
        "run/grasps.npz",
        f"run/trajectories{os.sep} (2 trajectories and their ROS exports)",
        "run/report.json",
    ]
    one = {k: v for k, v in files.items() if not k.startswith("trajectory 2")}
    assert written(one)[1].endswith("(1 trajectory and its ROS export)")
    assert written({"report": "run/report.json"}) == ["run/report.json"]
