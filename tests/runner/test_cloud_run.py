"""Sensor runs on a synthetic table scene: plane, target choice, frames of the written grasps."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from test_sensor_input import RULES, table_scene

from gracelang.cli import main
from gracelang.io.clouds import SensorInputError, read_pose
from gracelang.sensor import SensorInput, sensor_context


@pytest.fixture
def cloud(tmp_path):
    points, mask = table_scene()
    other = np.random.default_rng(1).uniform([0.3, 0.2, 0.0], [0.34, 0.24, 0.05], (800, 3))
    np.savez(tmp_path / "scan.npz", points=np.vstack([points, other]))
    return tmp_path / "scan.npz", np.r_[mask, np.zeros(len(other), bool)]


@pytest.mark.parametrize(
    "how",
    [{"near": (0.5, 0.0, 0.03)}, {"crop": (0.45, -0.05, -0.1, 0.55, 0.05, 0.2)}, {}],
)
def test_the_target_is_the_box_and_the_plane_is_kept_as_environment(cloud, how):
    path, _ = cloud
    seen = sensor_context(SensorInput(cloud=path, **how))
    assert np.allclose(np.abs(seen.plane[:3]), [0, 0, 1], atol=0.02) and seen.plane[2] > 0
    target = seen.context.object.points
    assert np.all(np.abs(target[:, :2] - [0.5, 0.0]) < 0.025)  # only the box, nothing else
    assert target[:, 2].max() > 0.05
    env = seen.context.environment_points
    assert (np.abs(env[:, 2]) < 0.01).mean() > 0.5  # mostly the table top
    (box,) = seen.context.scene.boxes
    assert np.isclose(box.T_world_box[2, 3] + box.half_extents[2], 0.0, atol=0.005)


def test_a_cloud_run_writes_grasps_in_the_cloud_and_base_frames(cloud, tmp_path):
    path, _ = cloud
    out, err = io.StringIO(), io.StringIO()
    argv = [RULES, "--cloud", str(path), "--near", "0.5,0,0.03", "--camera-pose", "0.1,0,0,0.3"]
    argv += ["--base=-0.2,0.1,0,0.5", "--samples", "8", "--steps", "1", "--out", "run"]
    code = main([*argv[:-1], str(tmp_path / "run")], out, err)
    assert code == 0, err.getvalue()
    folder = tmp_path / "run"
    assert {p.name for p in folder.iterdir()} == {"grasps.npz", "report.json", "grasps.png"}
    data = np.load(folder / "grasps.npz")
    T_world = data["transforms"]
    base, camera = read_pose("-0.2,0.1,0,0.5", "b"), read_pose("0.1,0,0,0.3", "c")
    assert np.allclose(base @ data["T_base_grasp"], T_world, atol=1e-6)
    assert np.allclose(camera @ data["T_cloud_grasp"], T_world, atol=1e-6)
    report = json.loads((folder / "report.json").read_text())
    assert report["sensor"]["executed"] is False and report["executed"] == []
    assert report["files"]["grasps"] == str(folder / "grasps.npz")


def test_the_support_plane_is_the_one_under_the_target_not_the_largest(tmp_path):
    rng = np.random.default_rng(2)
    floor = np.column_stack([rng.uniform(-1, 1, (20000, 2)), np.zeros(20000)])
    board = np.column_stack([rng.uniform([0.3, -0.4], [0.7, 0.4], (3000, 2)), np.full(3000, 0.3)])
    wall = np.column_stack(
        [np.full(3000, 0.7), rng.uniform(-0.4, 0.4, 3000), rng.uniform(0, 0.6, 3000)]
    )
    box = rng.uniform([0.48, -0.02, 0.3], [0.52, 0.02, 0.36], (800, 3))
    np.save(tmp_path / "shelf.npy", np.vstack([floor, board, wall, box]))
    seen = sensor_context(SensorInput(cloud=tmp_path / "shelf.npy", near=(0.5, 0.0, 0.3)))
    assert np.isclose(seen.plane[3], -0.3, atol=0.005) and seen.plane[2] > 0.99
    target = seen.context.object.points
    assert np.all(np.abs(target[:, :2] - [0.5, 0.0]) < 0.025) and target[:, 2].min() > 0.3


def test_a_target_joined_to_the_scene_is_refused(tmp_path):
    rng = np.random.default_rng(3)
    floor = np.column_stack([rng.uniform(-1, 1, (20000, 2)), np.zeros(20000)])
    beam = rng.uniform([-0.5, 0.0, 0.0], [0.5, 0.03, 0.03], (30000, 3))  # a 1 m beam on it
    np.save(tmp_path / "beam.npy", np.vstack([floor, beam]))
    with pytest.raises(SensorInputError, match="joined to other things; give --crop or --mask"):
        sensor_context(SensorInput(cloud=tmp_path / "beam.npy", near=(0.0, 0.0, 0.03)))
