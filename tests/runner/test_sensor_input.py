"""`gracec RULES --cloud/--depth`: bad input exits 2 with a golden message, nothing is written."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from gracelang.cli import main

ROOT = Path(__file__).resolve().parents[2]
RULES = str(ROOT / "rules" / "sec.grace")
GOLDEN = Path(__file__).parent / "golden" / "sensor_errors.txt"


def table_scene(n: int = 4000, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A 60 cm table top at z = 0 with a 4 cm box on it: (points (N, 3) [m], box mask (N,))."""
    rng = np.random.default_rng(seed)
    table = np.column_stack([rng.uniform([0.2, -0.3], [0.8, 0.3], (n, 2)), np.zeros(n)])
    box = rng.uniform([-0.02, -0.02, 0.0], [0.02, 0.02, 0.06], (n // 4, 3))
    box[np.arange(len(box)) % 3 == 0, 0] = 0.02  # points on the faces, not only inside
    box += [0.5, 0.0, 0.0]
    return np.vstack([table, box]), np.r_[np.zeros(n, bool), np.ones(len(box), bool)]


def write_inputs(folder: Path) -> None:
    points, mask = table_scene()
    np.savez(folder / "good.npz", points=points)
    np.save(folder / "good_mask.npy", mask)
    np.save(folder / "empty_mask.npy", np.zeros(len(points), bool))
    np.save(folder / "flat.npy", points[:, :2])
    bad = points.copy()
    bad[7] = np.nan
    np.save(folder / "nan.npy", bad)
    np.save(folder / "mm.npy", points * 1000)
    (folder / "cloud.xyz").write_text("0 0 0\n")
    depth = np.full((48, 64), 600, np.uint16)
    Image.fromarray(depth).save(folder / "depth.png")
    Image.fromarray(np.zeros((48, 64), np.uint8)).save(folder / "empty_mask.png")
    (folder / "K_no_fy.json").write_text(json.dumps({"fx": 60.0, "cx": 32.0, "cy": 24.0}))
    (folder / "K.json").write_text(json.dumps({"fx": 60, "fy": 60, "cx": 32, "cy": 24}))
    (folder / "K_small.json").write_text(
        json.dumps({"fx": 60, "fy": 60, "cx": 16, "cy": 12, "width": 32, "height": 24})
    )
    (folder / "pose.txt").write_text("1 0 0\n0 1 0\n")


CASES = {
    "wrong shape": ["--cloud", "flat.npy"],
    "nan rows": ["--cloud", "nan.npy"],
    "millimetres": ["--cloud", "mm.npy"],
    "unknown format": ["--cloud", "cloud.xyz"],
    "missing file": ["--cloud", "nothing.ply"],
    "empty point mask": ["--cloud", "good.npz", "--mask", "empty_mask.npy"],
    "empty image mask": [
        "--depth",
        "depth.png",
        "--intrinsics",
        "K.json",
        "--mask",
        "empty_mask.png",
    ],
    "missing intrinsics key": ["--depth", "depth.png", "--intrinsics", "K_no_fy.json"],
    "intrinsics size": ["--depth", "depth.png", "--intrinsics", "K_small.json"],
    "depth without intrinsics": ["--depth", "depth.png"],
    "bad pose file": ["--cloud", "good.npz", "--base", "pose.txt"],
    "bad crop": ["--cloud", "good.npz", "--crop", "0,0,0,1,1"],
    "empty crop": ["--cloud", "good.npz", "--crop", "2,2,2,3,3,3"],
    "two sources": ["--scene", "diner", "--cloud", "good.npz"],
    "no source": [],
    "object with a cloud": ["--cloud", "good.npz", "--object", "mug"],
}


def golden() -> dict[str, str]:
    entries = {}
    for block in GOLDEN.read_text().strip().split("\n\n"):
        name, message = block.split("\n", 1)
        entries[name.strip("[]")] = message
    return entries


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_sensor_input_exits_2_with_the_golden_message(case, tmp_path, monkeypatch):
    write_inputs(tmp_path)
    monkeypatch.chdir(tmp_path)
    out, err = io.StringIO(), io.StringIO()
    code = main([RULES, *CASES[case], "--out", "run"], out, err)
    message = err.getvalue().replace(str(tmp_path) + "/", "").strip().splitlines()[-1]
    assert code == 2, err.getvalue()
    assert message == golden()[case]
    assert "Traceback" not in err.getvalue()
    assert not (tmp_path / "run").exists() and not list(tmp_path.glob(".run*"))
