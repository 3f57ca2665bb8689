"""Size and opening time of report.html for a 200,000-point scene with 50 grasps.

    python -m benchmarks.bench_report [--points 200000] [--grasps 50] [--repeats 5] [--compare]

Prints the page's size (and what it is made of), the time to build it in Python, and the time
to open it in headless Chromium (SwiftShader WebGL, network cut): the page's own time from
navigation start to its first drawn frame (`data-ready-ms`), and the wall time of the whole
browser process (start-up, load, draw, DOM dump, exit). Medians of `--repeats`. The budget
is ≤ 5 MB and ≤ 2 s; nothing is asserted.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from benchmarks._machine import machine
from gracelang.report import render_html, report_payload
from gracelang.report.demo import demo_cloud, demo_grasps
from gracelang.report.headless import check_page, find_chromium
from gracelang.report.page import asset


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=200_000)
    parser.add_argument("--grasps", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--compare", action="store_true", help="two grasp sets side by side")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    cloud = demo_cloud(args.points)
    sets = [demo_grasps(args.grasps, 0, "grace")]
    sets += [demo_grasps(args.grasps, 1, "filter")] if args.compare else []
    start = time.perf_counter()
    page = render_html(report_payload(cloud, sets))
    build = time.perf_counter() - start
    size = len(page.encode("utf-8"))
    three = len(asset("three.min.js").encode("utf-8"))
    print(
        f"scene {args.points:,} points, {len(sets)} set(s) of {args.grasps} grasps: "
        f"report.html {size / 1e6:.2f} MB (three.js {three / 1e6:.2f} MB, data and viewer "
        f"{(size - three) / 1e6:.2f} MB); built in {build:.2f} s"
    )
    if find_chromium() is None:
        print("no Chromium: opening time not measured (apt-get install chromium)")
        return
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "report.html"
        path.write_text(page, encoding="utf-8")
        checks = [check_page(path) for _ in range(args.repeats)]
    ready = [float(c.attributes.get("ready-ms", "nan")) / 1e3 for c in checks]
    wall = [c.seconds for c in checks]
    status = {c.attributes.get("status", "?") for c in checks}
    print(
        f"headless Chromium, median of {args.repeats}: "
        f"first frame {statistics.median(ready):.2f} s "
        f"after navigation (min {min(ready):.2f}, max {max(ready):.2f}); whole browser process "
        f"{statistics.median(wall):.2f} s; status {', '.join(sorted(status))}; "
        f"{checks[0].attributes.get('points')} points and "
        f"{checks[0].attributes.get('grasps')} grasps drawn"
    )


if __name__ == "__main__":
    main()
