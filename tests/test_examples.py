"""The examples run as a user would run them."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).parents[1]


def run_example(name: str) -> str:
    """stdout of `python examples/NAME` from the repository root; fails on a non-zero exit."""
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / name)], capture_output=True, text=True, cwd=ROOT
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_embed_compiler_example_ranks_by_its_file() -> None:
    out = run_example("embed_compiler.py")
    assert "Hierarchy('height_first': high > down)" in out
    assert "levels satisfied from the top: 2" in out


def test_criteria_on_arrays_example_scores_and_compiles() -> None:
    out = run_example("criteria_on_arrays.py")
    assert "reachable" in out and "utility U" in out


def test_optimize_on_arrays_example_improves_the_samples() -> None:
    assert "U after GRaCE-OPT: best -1.000" in run_example("optimize_on_arrays.py")


def test_rank_graspnet_file_example_puts_the_wall_grasps_last() -> None:
    out = run_example("rank_graspnet_file.py")
    assert "5 grasps from graspnet" in out and "wrote ranked.yaml: 5 grasps" in out
    lines = [line for line in out.splitlines() if "file #" in line]
    assert all("tool score 0.9" not in line and "tool score 0.8" not in line for line in lines[:3])


def test_own_object_example_writes_a_scene_with_a_mesh_and_parts(tmp_path) -> None:
    from gracelang.scenes import load_scene

    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "own_object.py"), str(tmp_path / "own")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    spec = load_scene(tmp_path / "own" / "scene.toml").object("mug")
    assert spec.source is not None and [p.name for p in spec.source.parts] == ["handle", "rim"]
