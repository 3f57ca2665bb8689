"""The cloud and depth readers: every format round-trips, units and frames are right."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image
from plyfile import PlyData, PlyElement
from pypcd4 import PointCloud

from gracelang.io.clouds import SensorInputError, read_cloud, read_pose
from gracelang.io.depth import depth_to_points, read_depth, read_intrinsics

POINTS = np.random.default_rng(0).uniform(-0.5, 0.5, (50, 3))


def test_ply_with_colours_and_labels(tmp_path):
    rows = np.zeros(50, [(k, "f4") for k in "xyz"] + [(c, "u1") for c in ("red", "green", "blue")]
                    + [("label", "i4")])  # fmt: skip
    for k, axis in zip("xyz", POINTS.T, strict=True):
        rows[k] = axis
    rows["red"], rows["label"] = 255, np.arange(50) % 2
    PlyData([PlyElement.describe(rows, "vertex")]).write(tmp_path / "c.ply")
    cloud = read_cloud(tmp_path / "c.ply")
    assert np.allclose(cloud.points, POINTS, atol=1e-6)
    assert cloud.colors is not None and np.allclose(cloud.colors[:, 0], 1.0)
    assert cloud.labels is not None and cloud.labels.sum() == 25


def test_pcd_npz_and_organised_npy(tmp_path):
    PointCloud.from_xyz_points(POINTS.astype(np.float32)).save(tmp_path / "c.pcd")
    assert np.allclose(read_cloud(tmp_path / "c.pcd").points, POINTS, atol=1e-6)
    np.savez(tmp_path / "c.npz", xyz=POINTS, labels=np.ones(50))
    assert read_cloud(tmp_path / "c.npz").labels.tolist() == [1] * 50  # type: ignore[union-attr]
    organised = POINTS.reshape(5, 10, 3).copy()
    organised[0, 0] = np.nan
    np.save(tmp_path / "o.npy", organised)
    with pytest.raises(SensorInputError, match="--drop-nan"):
        read_cloud(tmp_path / "o.npy")
    assert len(read_cloud(tmp_path / "o.npy", drop_nan=True).points) == 49


def test_millimetres_are_accepted_with_the_scale(tmp_path):
    np.save(tmp_path / "mm.npy", POINTS * 1000 + 100)
    assert np.allclose(read_cloud(tmp_path / "mm.npy", scale=0.001).points, POINTS + 0.1)


def test_depth_back_projects_through_the_pinhole(tmp_path):
    K = {"K": [[100.0, 0, 32], [0, 100.0, 24], [0, 0, 1]], "depth_scale": 0.001}
    (tmp_path / "K.json").write_text(json.dumps(K))
    depth = np.zeros((48, 64), np.uint16)
    depth[24, 32], depth[24, 42] = 500, 1000  # the principal point, and 10 px to the right
    Image.fromarray(depth).save(tmp_path / "d.png")
    intrinsics = read_intrinsics(tmp_path / "K.json")
    points, pixels = depth_to_points(read_depth(tmp_path / "d.png", intrinsics), intrinsics)
    assert np.allclose(points, [[0, 0, 0.5], [0.1, 0, 1.0]])
    assert pixels.tolist() == [24 * 64 + 32, 24 * 64 + 42]


def test_poses_from_four_numbers_and_from_files(tmp_path):
    T = read_pose("0.1,0.2,0.3,1.5707963", "--base")
    assert np.allclose(T[:3, 3], [0.1, 0.2, 0.3]) and np.allclose(T[:3, 0], [0, 1, 0], atol=1e-6)
    np.savetxt(tmp_path / "T.txt", T)
    np.save(tmp_path / "T.npy", T)
    assert np.allclose(read_pose(str(tmp_path / "T.txt"), "--base"), T)
    assert np.allclose(read_pose(str(tmp_path / "T.npy"), "--base"), T)
    np.savetxt(tmp_path / "bad.txt", 2 * np.eye(4))
    with pytest.raises(SensorInputError, match="rigid transform"):
        read_pose(str(tmp_path / "bad.txt"), "--base")
