"""The run's report.html inputs that need no simulator: an empty set when no grasp was found."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gracelang.compiler import compile_file
from gracelang.report.demo import demo_cloud
from gracelang.report.page import read_payload
from gracelang.runner.report import RunReport
from gracelang.runner.report_html import no_grasps, write_run_html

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
