"""The report page: one self-contained HTML file (data, three.js, viewer, styles inlined).

Why three.js, inlined: a report must open from file:// with no network and stay small (a
200,000-point scene with 50 grasps ≤ 5 MB). plotly's offline bundle alone is 4.8 MB; viser's
HTML export needs its client bundle and a websocket-shaped recording. three.js is MIT, well kept,
and the classes the viewer uses tree-shake to about 0.57 MB (`assets/build_three.sh`), so the
scene data dominates a page. The Content-Security-Policy of the page forbids every load from
elsewhere, so that a stray URL shows up as a console error instead of a silent fetch.
"""

from __future__ import annotations

import html
import json
from collections.abc import Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.report.data import (
    MAX_GRASPS,
    MAX_POINTS,
    DrawnGrasps,
    ReportError,
    SceneCloud,
    default_view,
    pack_cloud,
    pack_grasps,
)

CSP = "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:"
DATA_OPEN = '<script type="application/json" id="grace-data">'
TEMPLATE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="{csp}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<script>{errors}</script>
<style>{css}</style>
</head>
<body data-status="loading">
<div id="view"></div>
<aside id="panel"></aside>
<div id="tip" hidden></div>
{data_open}{data}</script>
<script>{three}</script>
<script>{panel}</script>
<script>{viewer}</script>
</body>
</html>
"""


def asset(name: str) -> str:
    """The text of a file in `gracelang/report/assets/` (shipped inside the package)."""
    return resources.files("gracelang.report").joinpath("assets", name).read_text("utf-8")


def report_payload(
    cloud: SceneCloud,
    sets: DrawnGrasps | Sequence[DrawnGrasps],
    title: str = "gracelang report",
    meta: Mapping[str, Any] | None = None,
    toward: np.ndarray | None = None,
    max_points: int = MAX_POINTS,
    max_grasps: int = MAX_GRASPS,
) -> dict[str, Any]:
    """Everything the page draws, as one JSON-ready dict; two sets make a comparison."""
    sets = [sets] if isinstance(sets, DrawnGrasps) else list(sets)
    if not 1 <= len(sets) <= 2:
        raise ReportError(f"a report shows one grasp set or compares two, got {len(sets)}")
    return {
        "format": "gracelang-report/1",
        "title": title,
        "meta": dict(meta or {}),
        "cloud": pack_cloud(cloud, max_points),
        "sets": [pack_grasps(s, max_grasps) for s in sets],
        "view": default_view(sets, cloud, toward),
    }


def render_html(payload: Mapping[str, Any]) -> str:
    """The page for a payload of `report_payload`; `</` is escaped so no string ends a script."""
    data = json.dumps(payload, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    return TEMPLATE.format(
        csp=CSP,
        data_open=DATA_OPEN,
        title=html.escape(str(payload.get("title", "gracelang report"))),
        errors=asset("errors.js"),
        css=asset("viewer.css"),
        data=data,
        three=asset("three.min.js"),
        panel=asset("panel.js"),
        viewer=asset("viewer.js"),
    )


def read_payload(page: str) -> dict[str, Any]:
    """The payload embedded in a page of `render_html` (tests, tools that reread a report)."""
    start = page.find(DATA_OPEN)
    end = page.find("</script>", start)
    if start < 0 or end < 0:
        raise ReportError("no gracelang report data in this page")
    return json.loads(page[start + len(DATA_OPEN) : end])


def write_report_html(
    path: str | Path,
    cloud: SceneCloud,
    sets: DrawnGrasps | Sequence[DrawnGrasps],
    title: str = "gracelang report",
    meta: Mapping[str, Any] | None = None,
    toward: np.ndarray | None = None,
) -> Path:
    """Write the self-contained report page for one grasp set, or a comparison of two."""
    path = Path(path)
    page = render_html(report_payload(cloud, sets, title, meta, toward))
    path.write_text(page, encoding="utf-8")
    return path
