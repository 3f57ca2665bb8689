"""`gracec rank` and `gracec run --export` through `main(argv)`, on the small bowl scene."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from cli_testkit import run, small_rules

from gracelang import sim
from gracelang.io import read_grasps, write_grasps

RULES = small_rules(samples=4)


@pytest.fixture
def rules(tmp_path: Path) -> str:
    path = tmp_path / "clear.grace"
    path.write_text(RULES)
    return str(path)


@pytest.fixture
def grasp_file(tmp_path: Path) -> Path:
    """Six top-down grasps over the bowl scene's target, 5 cm to 30 cm above it, as YAML."""
    scene = sim.load_scene("bowl")
    centre = scene.object(scene.target).T_world_object[:3, 3]
    T = np.tile(np.diag([1.0, -1.0, -1.0, 1.0]), (6, 1, 1))  # approach straight down
    T[:, :3, 3] = centre + np.outer(np.linspace(0.05, 0.30, 6) + 0.1034, [0.0, 0.0, 1.0])
    return write_grasps(tmp_path / "grasps.yaml", T, "graspgen")


def test_rank_orders_by_utility_and_exports(rules: str, grasp_file: Path, tmp_path: Path) -> None:
    folder = tmp_path / "ranked"
    code, out, err = run(
        "rank", rules, "--grasps", str(grasp_file), "--scene", "bowl", "--top", "3",
        "--export", "csv", "--out", str(folder),
    )  # fmt: skip
    assert code == 0, err
    assert "6 grasps" in out and "file #" in out and "fails" in out
    ranked = read_grasps(folder / "grasps.npz")
    assert np.all(np.diff(ranked.scores) <= 0)  # best first
    order = ranked.extra["source_index"].astype(int)
    assert sorted(order) == list(range(6))
    given = read_grasps(grasp_file).T_world_grasp
    np.testing.assert_allclose(ranked.T_world_grasp, given[order], atol=1e-12)
    exported = read_grasps(folder / "grasps-csv.csv")
    np.testing.assert_allclose(exported.T_world_grasp, ranked.T_world_grasp, atol=1e-9)
    report = json.loads((folder / "report.json").read_text())
    assert report["method"] == "rank" and report["executed"] == []


def test_rank_refines_and_executes(rules: str, grasp_file: Path, tmp_path: Path) -> None:
    folder = tmp_path / "refined"
    code, out, err = run(
        "rank", rules, "--grasps", str(grasp_file), "--scene", "bowl", "--top", "2",
        "--refine", "--execute", "--out", str(folder),
    )  # fmt: skip
    assert code == 0, err
    assert "refining the best 4 (grace)" in err and "refined (grace):" in out
    refined = read_grasps(folder / "refined.npz")
    assert len(refined) == 4  # the population started from the best 4 (samples = 4)
    report = json.loads((folder / "report.json").read_text())
    assert report["method"] == "grace"
    assert report["summary"]["outcome"] in ("executed", "no_grasp")
    assert len(report["executed"]) <= 2


def test_run_exports_its_grasps(rules: str, tmp_path: Path) -> None:
    folder = tmp_path / "run"
    code, _, err = run(
        rules, "--scene", "bowl", "--no-execute", "--export", "graspgen", "--out", str(folder)
    )
    assert code == 0, err
    own = np.load(folder / "grasps.npz")
    exported = read_grasps(folder / "grasps-graspgen.yaml")
    np.testing.assert_allclose(exported.T_world_grasp, own["transforms"], atol=1e-9)
    np.testing.assert_allclose(exported.scores, own["utility"], atol=1e-12)


def test_rank_bad_inputs_exit_cleanly(rules: str, tmp_path: Path) -> None:
    np.savez(tmp_path / "cgn.npz", pred_grasps_cam={-1: np.eye(4)[None]}, scores={-1: [1.0]})
    code, _, err = run("rank", rules, "--grasps", str(tmp_path / "cgn.npz"), "--scene", "bowl")
    assert code == 3 and "loading a pickle runs code from the file" in err
    assert "--trusted" in err and "Traceback" not in err
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    code, _, err = run("rank", rules, "--grasps", str(tmp_path / "bad.csv"), "--scene", "bowl")
    assert code == 3 and "bad.csv: line 1: header 'a,b'" in err
    code, _, err = run(
        "rank", rules, "--grasps", "x.npz", "--scene", "bowl", "--export", "contact-graspnet"
    )
    assert code == 2 and "--export contact-graspnet needs --camera-pose" in err
    code, _, err = run("rank", rules, "--grasps", "x.npz", "--scene", "bowl", "--keep-order",
                       "--refine")  # fmt: skip
    assert code == 2 and "give one of the two" in err
