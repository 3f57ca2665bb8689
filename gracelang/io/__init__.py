"""Readers and writers: grasps in other tools' formats, and sensor data (clouds, depth images).

    grasps = read_grasps("predictions.npz", trusted=True, T_world_cam=T)  # Contact-GraspNet
    write_grasps("grasps.yaml", grasps)                                    # GraspGen's YAML

Every reader returns a `GraspSet` in gracelang's grasp frame (origin at the Panda hand base,
+z approach, +x closing); each format module documents its frame conversion and the tests in
tests/io pin it with known poses. `FORMATS` lists the formats by name; it is plain data, and
the readers (numpy, h5py, yaml) are imported on first use. Sensor data: `read_cloud` (PLY,
PCD, NPY, NPZ), `read_depth` with `read_intrinsics`, `read_pose`.
"""

from typing import TYPE_CHECKING

from gracelang.errors import GraspFormatError
from gracelang.io.catalog import FORMATS
from gracelang.io.format import Format
from gracelang.lazy import lazy_exports

_LAZY = {
    "GraspSet": "gracelang.io.graspset",
    "guess_format": "gracelang.io.registry",
    "read_grasps": "gracelang.io.registry",
    "write_grasps": "gracelang.io.registry",
    **dict.fromkeys(
        ("SensorCloud", "SensorInputError", "read_cloud", "read_pose"), "gracelang.io.clouds"
    ),
    **dict.fromkeys(
        ("Intrinsics", "depth_to_points", "read_depth", "read_intrinsics"), "gracelang.io.depth"
    ),
}

__all__ = [
    "FORMATS",
    "Format",
    "GraspFormatError",
    "GraspSet",
    "Intrinsics",
    "SensorCloud",
    "SensorInputError",
    "depth_to_points",
    "guess_format",
    "read_cloud",
    "read_depth",
    "read_grasps",
    "read_intrinsics",
    "read_pose",
    "write_grasps",
]

if TYPE_CHECKING:
    from gracelang.io.clouds import SensorCloud, SensorInputError, read_cloud, read_pose
    from gracelang.io.depth import Intrinsics, depth_to_points, read_depth, read_intrinsics
    from gracelang.io.graspset import GraspSet
    from gracelang.io.registry import guess_format, read_grasps, write_grasps

__getattr__ = lazy_exports(__name__, _LAZY, globals())
