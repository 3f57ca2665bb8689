"""The examples run as a user would run them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[1]


def test_embed_compiler_example_ranks_by_its_file() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples/embed_compiler.py")],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    assert "Hierarchy('height_first': high > down)" in done.stdout
    assert "levels satisfied from the top: 2" in done.stdout


def test_criteria_on_arrays_example_scores_and_compiles() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples/criteria_on_arrays.py")],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    assert "reachable" in done.stdout and "utility U" in done.stdout


def test_optimize_on_arrays_example_improves_the_samples() -> None:
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples/optimize_on_arrays.py")],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    assert "U after GRaCE-OPT: best -1.000" in done.stdout
