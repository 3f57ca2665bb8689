"""Open a report in headless Chromium with no network: what the page says of itself, a picture.

The viewer writes its counts into `<body data-*>` once it has drawn (`data-status`, `-grasps`,
`-points`, `-errors`, `-ready-ms`); `--dump-dom` returns the DOM after the load, and Chromium's
log on stderr carries the console messages. WebGL runs on SwiftShader (software): headless
Chromium has no GPU here, and without `--enable-unsafe-swiftshader` it warns that its automatic
software fallback is deprecated. The network is cut by a resolver rule and a dead proxy, on
top of the page's own Content-Security-Policy.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from gracelang.errors import GraceRuntimeError

BINARIES = ("chromium", "chromium-browser", "google-chrome")
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--proxy-server=127.0.0.1:9",
    "--enable-logging=stderr",
    "--hide-scrollbars",
)
CONSOLE = re.compile(r":(INFO|WARNING|ERROR):CONSOLE[^\]]*\] \"(.*)\", source: (.*)")


@dataclass(frozen=True)
class PageCheck:
    """What the page reported about itself after loading."""

    attributes: dict[str, str]  # body data-* attributes (without the `data-` prefix)
    dom: str  # the serialized DOM after the load
    console: list[str]  # console messages of the page, as logged by Chromium
    seconds: float  # [s] wall time of the whole browser process


def find_chromium() -> str | None:
    return next((path for b in BINARIES if (path := shutil.which(b))), None)


def _run(url: str, extra: list[str], timeout: float) -> tuple[str, str, float]:
    binary = find_chromium()
    if binary is None:
        raise GraceRuntimeError("no Chromium found (apt-get install chromium)")
    with tempfile.TemporaryDirectory() as profile:
        command = [binary, *FLAGS, f"--user-data-dir={profile}", *extra, url]
        start = time.perf_counter()
        done = subprocess.run(command, capture_output=True, text=True, timeout=timeout)
        seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise GraceRuntimeError(f"chromium exited {done.returncode}: {done.stderr[-2000:]}")
    return done.stdout, done.stderr, seconds


def check_page(
    html_path: str | Path,
    size: tuple[int, int] = (1400, 900),
    timeout: float = 60,
    fragment: str = "",
) -> PageCheck:
    """Load the page (with `#fragment`, the viewer's initial state), return the body's data
    attributes, the DOM and the console messages."""
    url = Path(html_path).resolve().as_uri() + (f"#{fragment}" if fragment else "")
    dom, log, seconds = _run(url, ["--dump-dom", f"--window-size={size[0]},{size[1]}"], timeout)
    tags = [t for t in re.findall(r"<body(\s[^>]*)?>", dom) if "data-status" in t]
    attributes = dict(re.findall(r'data-([\w-]+)="([^"]*)"', tags[-1] if tags else ""))
    console = [f"{m[0]}: {m[1]} ({m[2]})" for m in CONSOLE.findall(log)]
    return PageCheck(attributes, dom, console, seconds)


def screenshot(
    html_path: str | Path, png_path: str | Path, size: tuple[int, int] = (1400, 900)
) -> Path:
    """A PNG of the page as it first draws."""
    png = Path(png_path).resolve()
    url = Path(html_path).resolve().as_uri()
    _run(url, [f"--screenshot={png}", f"--window-size={size[0]},{size[1]}"], 60)
    return png
