"""`--extraction` and `--motion` reach the executor: the CLI's choices are the simulator's, a
run with `--extraction lift` executes the fixed 15 cm lift (its motion is in the report's
details), and one with `--motion tracked` follows its trajectories with the motors."""

from __future__ import annotations

import json
from pathlib import Path

from cli_testkit import run, small_rules

from gracelang.cli.run import EXTRACTIONS, MOTIONS
from gracelang.sim import execute, extraction


def test_the_cli_choices_are_the_simulators():
    assert EXTRACTIONS == extraction.EXTRACTIONS
    assert MOTIONS == execute.MOTIONS


def test_lift_reaches_the_executed_grasps(tmp_path: Path) -> None:
    rules = tmp_path / "clear.grace"
    rules.write_text(small_rules(samples=8))
    out_dir = tmp_path / "run"
    argv = [str(rules), "--scene", "bowl", "--top", "1", "--workers", "1", "--out", str(out_dir)]
    code, _, err = run(*argv, "--extraction", "lift")
    assert code == 0, err
    executed = json.loads((out_dir / "report.json").read_text())["executed"]
    closed = [g for g in executed if "moved" in g["detail"]]  # grasps that got to close
    assert closed and all("(lift 15.0 cm)" in g["detail"] for g in closed)
    code, _, err = run(*argv, "--extraction", "yank")
    assert code == 2 and "--extraction" in err


def test_the_motion_is_recorded_and_checked(tmp_path: Path) -> None:
    rules = tmp_path / "clear.grace"
    rules.write_text(small_rules(samples=8))
    out_dir = tmp_path / "run"
    argv = [str(rules), "--scene", "bowl", "--top", "1", "--workers", "1"]
    code, _, err = run(*argv, "--out", str(out_dir), "--motion", "tracked")
    assert code == 0, err
    report = json.loads((out_dir / "report.json").read_text())
    assert report["execution"] == {"motion": "tracked", "extraction": "extract"}
    code, _, err = run(*argv, "--motion", "teleport")
    assert code == 2 and "--motion" in err
