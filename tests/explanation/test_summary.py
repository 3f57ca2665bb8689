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


def test_the_run_table_shows_a_threshold_and_the_levels_it_decides() -> None:
    """clear >= 0.95: the heading names the bar, the cells are the backends' p, and the grasp
    with p(clear) 0.93 holds one level though it ranks first by U."""
    import torch

    from gracelang.artifacts import RunReport
    from gracelang.compiler.evaluation import Evaluation
    from gracelang.explanation.summary import summary_table
    from gracelang.optim.result import OptimizationResult

    p = torch.tensor([[0.99, 0.99, 0.93], [0.99, 0.9, 0.97]], dtype=torch.float64)
    evaluation = Evaluation(
        ("stable", "reachable", "clear"), torch.logit(p), (0, 1, 1), 2, thresholds=(0.5, 0.5, 0.95)
    )
    grasps = torch.eye(4, dtype=torch.float64).expand(2, 4, 4)
    result = OptimizationResult("grace", {}, grasps, evaluation, evaluation, ())
    report = RunReport(
        rules="r.grace",
        spec_hash="h",
        scene="shelf",
        target="mug",
        seed=0,
        method="grace",
        params={},
    )
    header, first, second = summary_table(report, result).splitlines()[1:4]
    assert header.split()[2:5] == ["p(stable)", "p(reachable)", "p(clear)>0.95"]
    assert first.split()[2:6] == ["0.990", "0.990", "0.930", "1"]
    assert second.split()[2:6] == ["0.990", "0.900", "0.970", "2"]
    assert float(first.split()[1]) > float(second.split()[1])  # U: the order thresholds keep
