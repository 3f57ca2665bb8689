"""Sensor files from a simulated camera agree with the simulator's own back-projection."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from gracelang.io.clouds import read_pose
from gracelang.io.depth import depth_to_points, read_depth, read_intrinsics
from gracelang.sim.cameras import capture
from gracelang.sim.export import save_depth
from gracelang.sim.perception import perceive


def test_depth_png_intrinsics_and_pose_give_back_the_rendered_points(worlds, tmp_path):
    world = worlds("diner")
    camera = perceive(world, target="spatula").cameras[1]
    files = save_depth(world, camera, tmp_path, "spatula")
    K = read_intrinsics(files["intrinsics"])
    points, _ = depth_to_points(read_depth(files["depth"], K), K)
    T = read_pose(str(files["camera_pose"]), "--camera-pose")
    points_world = points @ T[:3, :3].T + T[:3, 3]
    with world.robot_out_of_view():
        rendered = capture(world.client, camera).points_world
    distance, _ = cKDTree(rendered).query(points_world)
    assert len(points_world) > 0.9 * len(rendered)
    assert np.median(distance) < 0.002  # within the 1 mm PNG quantisation and pixel spacing
