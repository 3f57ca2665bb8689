"""report.html in headless Chromium with the network cut: it draws, without console errors,
as many grasps as the report holds, and the picture is not blank.

Chromium is Debian's `chromium` package; when missing, the set-up installs it if it runs as
root with apt-get, and skips with the reason otherwise.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from gracelang.report import write_report_html
from gracelang.report.demo import demo_cloud, demo_grasps
from gracelang.report.headless import check_page, find_chromium, screenshot

BACKGROUND = np.array([0xF4, 0xF5, 0xF7])  # the viewer's clear colour
SIZE = (1200, 800)


@pytest.fixture(scope="module")
def chromium() -> str:
    found = find_chromium()
    if found is None and os.geteuid() == 0 and shutil.which("apt-get"):
        for step in (["apt-get", "update"], ["apt-get", "install", "-y", "chromium"]):
            subprocess.run(step, capture_output=True, timeout=900, check=False)
        found = find_chromium()
    if found is None:
        pytest.skip("no Chromium, and no root apt-get to install it (apt-get install chromium)")
    return found


def assert_draws(page: Path, grasps: list[int], png: Path) -> np.ndarray:
    check = check_page(page, SIZE)
    attrs = check.attributes
    assert attrs.get("status") == "ready", attrs
    assert "errors" not in attrs, attrs.get("last-error")
    # Chromium logs every console message at INFO; only SwiftShader's own notes are allowed
    bad = [m for m in check.console if "GL Driver Message" not in m]
    assert not bad, bad  # also where the page tried to load anything (CSP refusals)
    assert attrs["webgl"] == "yes"
    assert attrs["grasps-per-set"] == ",".join(map(str, grasps))
    assert int(attrs["grasps"]) == sum(grasps)
    screenshot(page, png, SIZE)
    image = np.asarray(Image.open(png).convert("RGB"), dtype=float)
    view = image[:, : SIZE[0] - 340]  # the 3D view, left of the panel
    drawn = np.abs(view - BACKGROUND).sum(axis=-1) > 30
    assert drawn.mean() > 0.05, f"only {drawn.mean():.1%} of the view is drawn"
    assert view.std() > 20  # points, hands and shading, not one flat colour
    return view


def test_report_draws_every_grasp(chromium: str, tmp_path: Path) -> None:
    grasps = demo_grasps(12)
    page = write_report_html(tmp_path / "report.html", demo_cloud(40_000), grasps)
    view = assert_draws(page, [12], tmp_path / "report.png")
    # the grasps are drawn in the U colours: some pixels are strongly blue or red
    blue_or_red = (np.abs(view[..., 2] - view[..., 0]) > 80).mean()
    assert blue_or_red > 0.002


@pytest.mark.slow
def test_comparison_draws_both_sets(chromium: str, tmp_path: Path) -> None:
    sets = [demo_grasps(8, 0, "grace"), demo_grasps(5, 1, "filter")]
    page = write_report_html(tmp_path / "compare.html", demo_cloud(20_000), sets)
    assert_draws(page, [8, 5], tmp_path / "compare.png")


@pytest.mark.slow
def test_a_page_that_reaches_for_the_network_is_caught(chromium: str, tmp_path: Path) -> None:
    page = write_report_html(tmp_path / "r.html", demo_cloud(1_000), demo_grasps(3))
    text = page.read_text().replace(
        '<div id="view">', '<img src="https://example.com/a.png"><div id="view">'
    )
    page.write_text(text)
    attrs = check_page(page, SIZE).attributes
    assert attrs["status"] == "error" and "example.com" in attrs["last-error"]


# Appended to a page by the test: hover, then click, the centre of grasp #1's first finger.
PROBE = """<script>
(function () {
  const r = window.graceReport;
  const mesh = r.views[0].grasps[0].group.children.filter((c) => c.isMesh)[1];
  const p = new THREE.Vector3();
  mesh.getWorldPosition(p);
  p.project(r.camera);
  const rect = r.canvas.getBoundingClientRect();
  const at = {
    clientX: rect.left + ((p.x + 1) / 2) * rect.width,
    clientY: rect.top + ((1 - p.y) / 2) * rect.height,
    bubbles: true,
  };
  r.canvas.dispatchEvent(new PointerEvent("pointermove", at));
  const tip = document.getElementById("tip");
  document.body.dataset.tip = tip.hidden ? "" : tip.textContent;
  r.canvas.dispatchEvent(new MouseEvent("click", at));
  document.body.dataset.detail = document.getElementById("detail").textContent;
})();
</script></body>"""


def test_hover_and_click_show_the_grasps_criteria(chromium: str, tmp_path: Path) -> None:
    grasps = demo_grasps(6, seed=3)
    page = write_report_html(tmp_path / "report.html", demo_cloud(5_000), grasps)
    page.write_text(page.read_text().replace("</body>", PROBE))
    attrs = check_page(page, SIZE, fragment="top=1").attributes  # only grasp #1 shown
    assert "errors" not in attrs, attrs.get("last-error")
    assert attrs["tip"].startswith("grace #1 U ")
    detail = attrs["detail"]
    assert "grace grasp #1" in detail and "executed: " in detail
    for name, p in zip(grasps.criteria, grasps.probabilities[0], strict=True):
        assert f"{name}{p:.3f}" in detail  # each criterion with its probability
