"""The ROS export's YAML reads back, with any YAML reader, as the message it was written from."""

from __future__ import annotations

import math

import pytest
import yaml

from gracelang.artifacts.trajectories import ros_yaml

MESSAGE = {
    "joint_names": ["panda_joint1", "a: 'quoted' \"name\"", "ünïcode"],
    "points": [
        {
            "positions": [0.0, -0.0, 1e-07, -2.5e-05, 123456.125, 3.0, 1e20],
            "velocities": [0.1, -1.0000001, 5e-324],
            "time_from_start": {"sec": 0, "nanosec": 0},
        },
        {
            "positions": [2.8973, -1.7628, math.pi],
            "velocities": [0.0, 0.0, 0.0],
            "time_from_start": {"sec": 3, "nanosec": 999999999},
            "on": True,
            "Odd Key": "x",
        },
    ],
}


@pytest.mark.parametrize("loader", [yaml.SafeLoader, yaml.CSafeLoader], ids=["python", "libyaml"])
def test_the_export_loads_as_the_same_message(loader: type) -> None:
    text = ros_yaml(MESSAGE)
    assert yaml.load(text, Loader=loader) == MESSAGE
    assert yaml.load(yaml.safe_dump(MESSAGE), Loader=loader) == yaml.load(text, Loader=loader)
    floats = yaml.load(text, Loader=loader)["points"][0]["positions"]
    assert all(isinstance(x, float) for x in floats)  # 1e-07 is no string
    assert text.count("\n") == 2 + len(MESSAGE["points"])  # a point a line


def test_a_non_finite_value_is_refused() -> None:
    with pytest.raises(ValueError, match="finite"):
        ros_yaml({"points": [{"positions": [float("nan")]}]})
