"""`gracec bench engines`: its grid, its rows' verdicts through the results file, its tables on
synthetic verdicts, and one short real run (slow)."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace
from pathlib import Path

import pytest
from bench_tasks import ok_row, spec

from gracelang.experiments.engines_table import (
    agreement_table,
    cause_table,
    depth_table,
    disagreement_list,
    judge_table,
    target_table,
)
from gracelang.experiments.grid import EXPERIMENTS
from gracelang.experiments.store import write_grasps_csv
from gracelang.experiments.sweep import ProgressPrinter, plan
from gracelang.experiments.tables import markdown
from gracelang.experiments.trial import EngineRecord, TrialRow

HELD = EngineRecord("pybullet", True, True, "success", "held", None, 0.01, 0.001)
TURNED = EngineRecord("mujoco", True, False, "success", "held", None, 0.6, 0.002, ("turned 34°",))
DROPPED = EngineRecord("mujoco", False, False, "grasp_failure", "dropped", None, 0.2, 0.05)


Verdicts = list[tuple[EngineRecord, EngineRecord, str | None, float]]


def _row(target: str, verdicts: Verdicts) -> TrialRow:
    """A row of 1 + len(verdicts) grasps: the judged ones first, then one the arm left out."""
    row = ok_row(replace(spec(target), top=len(verdicts) + 1), successes=len(verdicts))
    grasps = [
        replace(
            g,
            firm=True,
            engines=(a, replace(b, engine="mujoco")),
            disagreement=cause,
            pad_depth=depth,
        )
        for g, (a, b, cause, depth) in zip(row.grasps, verdicts, strict=False)
    ]
    left_out = replace(row.grasps[-1], executed=False, success=False, category="no_grasp")
    return replace(row, grasps=(*grasps, left_out))


def rows() -> list[TrialRow]:
    firm_mujoco = replace(HELD, engine="mujoco")
    return [
        _row(
            "mug",
            [
                (HELD, firm_mujoco, None, 0.02),
                (HELD, TURNED, "firm: in pybullet only; turned", 0.01),
            ],
        ),
        _row(
            "can",
            [(HELD, DROPPED, "held: in pybullet only", 0.003), (HELD, firm_mujoco, None, 0.03)],
        ),
    ]


def test_the_experiment_judges_grace_50_s_grasps_on_every_built_in_target_once() -> None:
    exp = EXPERIMENTS["engines"]
    assert [m.label for m in exp.methods] == ["GRaCE-50"]
    assert (exp.scenes, exp.seeds, exp.top, exp.table) == (("builtin",), 1, 10, "engines")
    specs, _ = plan(exp, scenes=["shelf"])
    assert specs and all(s.engines and s.seed == 0 for s in specs)
    assert specs[0].key != replace(specs[0], engines=False).key  # not a `targets` row


def test_the_verdicts_survive_the_results_file() -> None:
    row = rows()[0]
    back = TrialRow.from_dict(json.loads(row.to_json()))
    assert back == row
    assert back.grasps[1].engines[1].failures == ("turned 34°",)


def test_grasps_csv_has_each_engine_s_verdict(tmp_path: Path) -> None:
    path = write_grasps_csv(rows(), tmp_path / "grasps.csv")
    lines = list(csv.DictReader(path.open(encoding="utf-8")))
    assert [line["mujoco_firm"] for line in lines[:3]] == ["True", "False", ""]
    assert lines[1]["disagreement"] == "firm: in pybullet only; turned"
    assert float(lines[1]["pad_depth"]) == 0.01 and lines[2]["pybullet_held"] == ""


def test_judges_count_held_and_firm_of_the_judged_grasps() -> None:
    text = judge_table(rows())
    assert "| arm in the scene (PyBullet) | 4 | 4 (100 %) | 4 (100 %) | 4 |" in text
    assert "| floating hand, pybullet | 4 | 4 (100 %) | 4 (100 %) | 4 |" in text
    assert "| floating hand, mujoco | 4 | 3 (75 %) | 2 (50 %) | 2 |" in text
    assert "firm / ranked (6)" in text


def test_agreement_and_causes() -> None:
    text = agreement_table(rows())
    assert "| held | 3 (75 %) |" in text and "| firm | 2 (50 %) |" in text
    assert "| both | 2 (50 %) |" in text
    causes = cause_table(rows())
    assert "| firm: in pybullet only; turned | 1 | 10.0 mm |" in causes
    assert "| held: in pybullet only | 1 | 3.0 mm |" in causes
    assert "| (they agree) | 2 | 25.0 mm |" in causes
    assert "agree on every" in cause_table(rows()[:0])


def test_shallow_pinches_are_counted_apart() -> None:
    text = depth_table(rows())
    assert "| < 5 mm | 1 | 1 (100 %) | 1 (100 %) |" in text
    assert "| ≥ 5 mm | 3 | 0 (0 %) | 1 (33 %) |" in text


def test_per_target_and_each_disagreement() -> None:
    text = target_table(rows())
    assert "| shelf/mug | 2 | 2 | 2 | 2 | 2 | 2 | 1 | 1 |" in text
    assert "| shelf/can | 2 | 2 | 2 | 2 | 2 | 1 | 1 | 1 |" in text
    listing = disagreement_list(rows())
    assert "shelf/mug seed 0 #2: firm: in pybullet only; turned (10.0 mm between" in listing
    assert "mujoco: held; 34.4°, 0.20 cm (turned 34°)" in listing


def test_the_progress_line_says_how_often_the_engines_agree() -> None:
    stream = io.StringIO()
    ProgressPrinter(1, stream)(1, 1, rows()[0])
    assert "2/3 succeeded (2 firm)" in stream.getvalue()
    assert "engines agree on 1/2" in stream.getvalue()


def test_the_table_says_what_the_judge_is() -> None:
    text = markdown(EXPERIMENTS["engines"], rows())
    assert "floating hand on the target object alone" in text and "not the arm" in text
    assert "## Disagreements by cause" in text and "## Each disagreement" in text


@pytest.mark.slow
def test_a_short_real_run_judges_every_executed_grasp_in_both_engines(tmp_path: Path) -> None:
    pytest.importorskip("mujoco")
    from gracelang.experiments.sweep import run_experiment

    run = run_experiment(
        "engines", scenes=["shelf"], targets=["can"], top=2, out=tmp_path, progress=False
    )
    (row,) = run.rows
    executed = [g for g in row.grasps if g.executed]
    assert executed and all(len(g.engines) == 2 for g in executed)
    assert [e.engine for e in executed[0].engines] == ["pybullet", "mujoco"]
    assert "engines" in row.timings
    assert all(g.pad_depth is not None and 0 < g.pad_depth < 0.05 for g in executed)
    assert "## Agreement of the engines" in run.files["table"].read_text()
