"""The run's report.html inputs that need no simulator: an empty set when no grasp was found."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gracelang.compiler import compile_file
from gracelang.report.demo import demo_cloud
from gracelang.report.page import read_payload
from gracelang.runner.report import RunReport
from gracelang.runner.report_html import drawn_opening, no_grasps, write_run_html

ROOT = Path(__file__).parents[2]


def test_a_run_without_grasps_still_shows_the_cloud_and_why(tmp_path: Path) -> None:
    hierarchy = compile_file(ROOT / "rules" / "sec.grace")
    grasps = no_grasps("grace", hierarchy)
    report = RunReport("rules/sec.grace", hierarchy.spec_hash, "shelf", "mug", 0, "grace", {})
    report.no_grasp_reason = "the sampler found no candidate"
    page = write_run_html(tmp_path, report, grasps, demo_cloud(3_000), np.eye(4))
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
