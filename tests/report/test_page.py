"""The page: self-contained (no URL is loaded), its data readable back, one or two sets."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gracelang.report import ReportError, render_html, report_payload, write_report_html
from gracelang.report.demo import demo_cloud, demo_grasps
from gracelang.report.page import read_payload


def test_page_inlines_everything_and_round_trips_its_data(tmp_path: Path) -> None:
    cloud, grasps = demo_cloud(5_000), demo_grasps(12)
    path = write_report_html(tmp_path / "r.html", cloud, grasps, "t </script> x", {"k": "v"})
    page = path.read_text()
    assert "Content-Security-Policy" in page and "default-src 'none'" in page
    assert not re.search(r"<script[^>]+src=|<link[^>]+href=|https?://(?!www\.w3\.org)", page)
    payload = read_payload(page)
    assert len(payload["sets"]) == 1 and len(payload["sets"][0]["grasps"]) == 12
    assert payload["cloud"]["count"] == 5_000 and payload["meta"] == {"k": "v"}
    assert "t &lt;/script&gt; x" in page  # the title is escaped


def test_comparison_takes_two_sets_and_no_more() -> None:
    cloud = demo_cloud(2_000)
    payload = report_payload(cloud, [demo_grasps(5, 0, "a"), demo_grasps(7, 1, "b")])
    assert [s["name"] for s in payload["sets"]] == ["a", "b"]
    assert read_payload(render_html(payload))["sets"][1]["total"] == 7
    with pytest.raises(ReportError, match="two"):
        report_payload(cloud, [demo_grasps(2)] * 3)


def test_camera_looks_at_the_grasps_from_the_given_side() -> None:
    payload = report_payload(demo_cloud(1_000), demo_grasps(10), toward=[-1.0, 0.0, 0.0])
    target, eye = payload["view"]["target"], payload["view"]["eye"]
    assert abs(target[0]) < 0.05 and abs(target[1]) < 0.05  # the mug at the origin
    assert eye[0] < target[0] and eye[2] > target[2]  # from -x, above
