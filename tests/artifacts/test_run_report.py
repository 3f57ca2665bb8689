"""report.json's executed entries: the firm-success fields written and read back."""

from __future__ import annotations

import json
import math

from gracelang.artifacts import ExecutedGrasp, RunReport


def report_with(*executed: ExecutedGrasp) -> RunReport:
    report = RunReport(
        rules="r.grace", spec_hash="h", scene="box", target="screwdriver", seed=0,
        method="grace", params={},
    )  # fmt: skip
    report.executed.extend(executed)
    return report


FIRM = ExecutedGrasp(1, 0.9, True, "success", "lifted", 1.2, True, 0.99, 0.01, 0.0004)
LOOSE = ExecutedGrasp(2, 0.8, True, "success", "lifted", 1.3, False, 0.95, math.radians(32), 0.03)
DROPPED = ExecutedGrasp(3, 0.7, False, "grasp_failure", "dropped", 1.1, False, 0.1, 1.2, 0.2)
NEVER_CLOSED = ExecutedGrasp(4, 0.6, False, "robot_error", "no IK solution", 0.2)


def test_executed_entries_round_trip_through_report_json() -> None:
    data = json.loads(report_with(FIRM, LOOSE, DROPPED, NEVER_CLOSED).to_json())
    back = [ExecutedGrasp.from_dict(entry) for entry in data["executed"]]
    assert back == [FIRM, LOOSE, DROPPED, NEVER_CLOSED]
    assert data["executed"][0]["firm"] is True and data["executed"][3]["rotation"] is None
    assert data["summary"]["successes"] == 2 and data["summary"]["firm_successes"] == 1


def test_an_entry_written_without_the_grip_reads_as_not_firm() -> None:
    old = {"rank": 1, "utility": 0.9, "success": True, "category": "success", "detail": "",
           "seconds": 1.0}  # fmt: skip
    g = ExecutedGrasp.from_dict(old)
    assert g.success and not g.firm and g.rise is None and g.grip_text() == ""


def test_grip_text_gives_each_measurement() -> None:
    assert LOOSE.grip_text() == "rose 95% of the lift, turned 32°, slid 3.0 cm in the hand"
    assert ExecutedGrasp(1, 0, True, "success", "", 0, True, None, 0.0, 0.0).grip_text() == (
        "turned 0°, slid 0.0 cm in the hand"
    )


def test_the_run_summary_shows_firm_beside_the_outcome() -> None:
    import torch

    from gracelang.compiler.evaluation import Evaluation
    from gracelang.explanation.summary import summary_table
    from gracelang.optim.result import OptimizationResult

    logits = torch.logit(torch.full((4, 1), 0.9, dtype=torch.float64))
    evaluation = Evaluation(("stable",), logits, (0,), 1)
    grasps = torch.eye(4, dtype=torch.float64).expand(4, 4, 4)
    result = OptimizationResult("grace", {}, grasps, evaluation, evaluation, ())
    lines = summary_table(report_with(FIRM, LOOSE, DROPPED), result).splitlines()
    assert lines[1].split() == ["rank", "U", "p(stable)", "levels", "outcome", "firm"]
    assert [line.split()[-2:] for line in lines[2:6]] == [
        ["success", "yes"], ["success", "no"], ["grasp_failure", "-"], ["-", "-"]
    ]  # fmt: skip
    assert "executed 3: 2 succeeded (1 firm), top-1 succeeded firmly" in "\n".join(lines)
