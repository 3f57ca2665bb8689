"""The wheel carries the grammar: a non-editable install can parse files."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_wheel_ships_grammar_and_parses_without_the_checkout(tmp_path: Path) -> None:
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(tmp_path),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    wheel = next(tmp_path.glob("gracelang-*.whl"))
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as archive:
        assert "gracelang/grammar/grace.lark" in archive.namelist()
        assets = ("three.min.js", "LICENSE-three.txt", "viewer.js", "panel.js", "viewer.css")
        for asset in assets:
            assert f"gracelang/report/assets/{asset}" in archive.namelist()  # report.html's
        archive.extractall(site)
    script = (
        "import sys; sys.path.insert(0, sys.argv[1]);"
        "import gracelang; assert gracelang.__file__.startswith(sys.argv[1]), gracelang.__file__;"
        "h = gracelang.compile_source('criterion s = stability.net()\\npriority 1: s\\n');"
        "print(h.criterion_names)"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(site)], cwd=tmp_path, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    assert "('s',)" in done.stdout
