"""Sensor files from a simulated scene, as a real camera would write them.

`save_cloud` writes the fused cloud of all cameras (robot excluded) and the target's per-point
mask; `save_depth` writes one camera's 16-bit depth PNG (millimetres), intrinsics JSON, mask
PNG, colour PNG and its pose. They let `gracec --cloud/--depth` runs be checked against the
scene they came from (benchmarks/bench_cloud.py) without a real sensor.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from gracelang.scenes.model import CameraSpec
from gracelang.sim.cameras import depth_view
from gracelang.sim.perception import Perception
from gracelang.sim.world import World


def save_cloud(perception: Perception, path: Path, target: str) -> tuple[Path, Path]:
    """Write the cloud (.npz with `points`, or .ply/.pcd by suffix) and `<stem>_mask.npy`."""
    world = perception.world
    robot = world.robot.body if world.robot is not None else -2
    keep = perception.body_ids != robot
    points = perception.points_world[keep]
    mask = perception.body_ids[keep] == world.objects[target].body
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".npz":
        np.savez(path, points=points)
    elif path.suffix == ".ply":
        import trimesh

        trimesh.PointCloud(points).export(path)
    else:
        from pypcd4 import PointCloud

        PointCloud.from_xyz_points(points.astype(np.float32)).save(path)
    mask_path = path.with_name(path.stem + "_mask.npy")
    np.save(mask_path, mask)
    return path, mask_path


def save_depth(world: World, camera: CameraSpec, folder: Path, target: str) -> dict[str, Path]:
    """Write depth.png (uint16 mm), K.json, mask.png, color.png and camera_pose.txt (4x4)."""
    from PIL import Image

    folder.mkdir(parents=True, exist_ok=True)
    with world.robot_out_of_view():
        view = depth_view(world.client, camera)
    files = {
        "depth": folder / "depth.png",
        "intrinsics": folder / "K.json",
        "mask": folder / "mask.png",
        "color": folder / "color.png",
        "camera_pose": folder / "camera_pose.txt",
    }
    millimetres = np.round(view.depth * 1000).astype(np.uint16)
    Image.fromarray(millimetres).save(files["depth"])
    target_body = world.objects[target].body
    Image.fromarray(((view.segmentation == target_body) * 255).astype(np.uint8)).save(files["mask"])
    Image.fromarray(view.rgb).save(files["color"])
    files["intrinsics"].write_text(json.dumps({**view.intrinsics, "depth_scale": 0.001}))
    np.savetxt(files["camera_pose"], view.T_world_optical)
    return files
