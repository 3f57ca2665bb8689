"""Interactive 3D reports of grasps: one self-contained HTML page per run or comparison."""

from __future__ import annotations

from gracelang.report.data import MAX_GRASPS, DrawnGrasps, Outcome, ReportError, SceneCloud
from gracelang.report.page import render_html, report_payload, write_report_html

__all__ = [
    "MAX_GRASPS",
    "DrawnGrasps",
    "Outcome",
    "ReportError",
    "SceneCloud",
    "render_html",
    "report_payload",
    "write_report_html",
]
