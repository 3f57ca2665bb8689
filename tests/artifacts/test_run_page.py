"""The run's report.html inputs that need no simulator: an empty set when no grasp was found."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gracelang.artifacts import RunFolder, RunReport
from gracelang.artifacts.page import drawn_opening, no_drawn_grasps, write_run_page
from gracelang.compiler import compile_file
from gracelang.report.demo import demo_cloud
from gracelang.report.page import read_payload

ROOT = Path(__file__).parents[2]


def test_a_run_without_grasps_still_shows_the_cloud_and_why(tmp_path: Path) -> None:
    hierarchy = compile_file(ROOT / "rules" / "sec.grace")
    grasps = no_drawn_grasps("grace", hierarchy)
    report = RunReport(
        rules="rules/sec.grace", spec_hash=hierarchy.spec_hash, scene="shelf", target="mug",
        seed=0, method="grace", params={},
    )  # fmt: skip
    report.no_grasp_reason = "the sampler found no candidate"
    folder = RunFolder(tmp_path / "run")
    write_run_page(folder, report, grasps, demo_cloud(3_000), np.eye(4))
    assert report.files["html"] == str(tmp_path / "run" / "report.html")
    page = folder.publish() / "report.html"
    payload = read_payload(page.read_text())
    assert payload["sets"][0]["grasps"] == []
    assert payload["sets"][0]["criteria"] == list(hierarchy.criterion_names)
    assert payload["meta"]["outcome"] == "the sampler found no candidate"
    assert payload["cloud"]["count"] == 3_000


def test_the_hand_is_drawn_at_the_opening_the_collision_criterion_checks(tmp_path: Path) -> None:
    rules = tmp_path / "r.grace"
    rules.write_text("criterion c = collision.boxes(opening = 5 cm)\npriority 1: c\n")
    assert drawn_opening(compile_file(rules)) == pytest.approx(0.05)
    rules.write_text("criterion s = stability.antipodal()\npriority 1: s\n")
    assert drawn_opening(compile_file(rules)) is None  # the report's default: fully open
