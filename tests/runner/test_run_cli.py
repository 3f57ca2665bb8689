"""The main job through `main(argv)`: a small scene, perceived, optimized, executed, reported."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_testkit import run, small_rules

from gracelang.report.page import read_payload

RULES = small_rules(samples=8)


@pytest.fixture
def rules(tmp_path: Path) -> str:
    path = tmp_path / "clear.grace"
    path.write_text(RULES)
    return str(path)


def test_run_writes_grasps_report_and_picture(rules: str, tmp_path: Path) -> None:
    out_dir = tmp_path / "run"
    code, out, err = run(rules, "--scene", "bowl", "--top", "2", "--out", str(out_dir))
    assert code == 0, err
    assert "optimizing (grace)" in err and "run folder:" in out
    report = json.loads((out_dir / "report.json").read_text())
    assert report["scene"] == "bowl" and report["method"] == "grace"
    assert report["spec_hash"] and report["versions"]["torch"].startswith("2.13")
    assert set(report["timings"]) >= {"perception", "optimization"}
    summary = report["summary"]
    assert summary["outcome"] in ("executed", "no_grasp")
    if summary["outcome"] == "executed":
        assert 1 <= summary["executed"] <= 2
        assert all(g["category"] for g in report["executed"])
    grasps = np.load(out_dir / "grasps.npz")
    assert grasps["transforms"].shape[1:] == (4, 4) and "p_clear" in grasps
    assert (out_dir / "grasps.png").stat().st_size > 10_000
    page = read_payload((out_dir / "report.html").read_text())
    assert report["files"]["html"].endswith("report.html")
    drawn = page["sets"][0]["grasps"]
    assert len(drawn) == min(50, len(grasps["transforms"]))
    assert np.allclose(np.reshape(drawn[0]["T"], (4, 4)), grasps["transforms"][0], atol=1e-6)
    assert [g["outcome"]["category"] for g in drawn if g["outcome"]] == [
        g["category"] for g in report["executed"]
    ]
    names = [e["name"] for e in page["cloud"]["legend"]]
    assert any(n.startswith(report["target"] + ":") for n in names)  # the target by part


def test_run_without_execution_and_with_overrides(rules: str, tmp_path: Path) -> None:
    code, _, err = run(
        rules,
        "--scene",
        "bowl",
        "--no-execute",
        "--samples",
        "4",
        "--method",
        "filter",
        "--seed",
        "2",
        "--out",
        str(tmp_path / "r"),
    )
    assert code == 0, err
    report = json.loads((tmp_path / "r" / "report.json").read_text())
    assert report["method"] == "filter" and report["params"]["samples"] == 4
    assert report["seed"] == 2 and report["executed"] == []


def test_unknown_object_and_unreadable_sentence_exit_three(rules: str) -> None:
    code, _, err = run(rules, "--scene", "bowl", "--object", "teapot")
    assert code == 3 and "no object 'teapot'" in err
    code, _, err = run(rules, "--scene", "bowl", "--say", "sing me a song")
    assert code == 3 and "could not read a task" in err


def test_unknown_scene_exits_three_with_the_builtin_names(rules: str) -> None:
    code, _, err = run(rules, "--scene", "kitchen")
    assert code == 3 and "shelf" in err
