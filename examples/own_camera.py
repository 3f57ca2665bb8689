"""Your own camera: a point cloud file, or a depth image with intrinsics, and no simulator.

    python examples/own_camera.py [FOLDER]          # writes FOLDER (default: own_camera/)
    gracec rules/sec.grace --cloud own_camera/scan.ply --near 0.5,0.05,0.01
    gracec rules/sec.grace --depth own_camera/depth.png --intrinsics own_camera/K.json \
        --camera-pose own_camera/camera_pose.txt --mask own_camera/mask.png

A real sensor would give you these files; here they come from a simulated camera looking at the
built-in 'diner' scene, written in the formats real ones use: the fused cloud as PLY (metres,
world frame = robot base), one camera's 16-bit depth PNG in millimetres, its intrinsics as JSON
(fx, fy, cx, cy, width, height, depth_scale), the camera pose as a 4x4 text matrix (optical
frame: x right, y down, z forward) and a mask of the target (the spatula). See
docs/own-camera.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

from gracelang.sim import build_world, perceive
from gracelang.sim.export import save_cloud, save_depth


def main() -> None:
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "own_camera")
    with build_world("diner") as world:
        seen = perceive(world, target="spatula")
        cloud, _ = save_cloud(seen, folder / "scan.ply", "spatula")
        files = save_depth(world, seen.cameras[1], folder, "spatula")
        position = world.object_pose("spatula")[:3, 3]
    print(f"wrote {cloud}, " + ", ".join(str(p) for p in files.values()))
    print(f"the spatula lies at {', '.join(f'{v:.3f}' for v in position)} (world frame)")


if __name__ == "__main__":
    main()
