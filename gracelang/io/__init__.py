"""Readers and writers: other tools' grasp formats, and sensor data (clouds, depth images)."""

# sensor data (issue 14)
from gracelang.io.clouds import SensorCloud, SensorInputError, read_cloud, read_pose
from gracelang.io.depth import Intrinsics, depth_to_points, read_depth, read_intrinsics

__all__ = [
    "Intrinsics",
    "SensorCloud",
    "SensorInputError",
    "depth_to_points",
    "read_cloud",
    "read_depth",
    "read_intrinsics",
    "read_pose",
]
