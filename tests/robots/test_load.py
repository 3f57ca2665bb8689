"""Robot descriptions that cannot be used fail with a message naming the file and the key."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from gracelang.robots import RobotError, load_robot, resolve_robot, shipped_names
from gracelang.robots.shipped import path_of
from tests.robots.box_gripper import BOX_GRIPPER

PANDA = path_of("panda").read_text(encoding="utf-8")


def _write(tmp_path: Path, text: str, name: str = "robot.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _panda_with(tmp_path: Path, old: str, new: str) -> Path:
    assert old in PANDA
    return _write(tmp_path, PANDA.replace(old, new, 1))


def _fails(path: Path, *fragments: str) -> str:
    with pytest.raises(RobotError) as caught:
        load_robot(path)
    message = str(caught.value)
    for fragment in (str(path), *fragments):
        assert fragment in message, message
    return message


def test_every_shipped_description_loads() -> None:
    assert "panda" in shipped_names()
    for name in shipped_names():
        robot = resolve_robot(name)
        assert robot.name == name
        assert robot.arm.dof in (6, 7) and robot.gripper.max_opening > 0


@pytest.mark.parametrize("value", ["0.0", "-0.02"])
def test_a_zero_or_negative_opening(tmp_path: Path, value: str) -> None:
    path = _panda_with(tmp_path, "max_opening = 0.08", f"max_opening = {value}")
    _fails(path, "gripper.max_opening", "must be > 0")


def test_a_finger_tip_thicker_than_its_finger(tmp_path: Path) -> None:
    old = "thickness = 0.0264, width = 0.022 }"
    path = _panda_with(tmp_path, old, "thickness = 0.0264, width = 0.022, tip_thickness = 0.03 }")
    _fails(path, "gripper.finger.tip_thickness", "thicker than the finger (0.0264)")


def test_an_unknown_key_is_named_with_the_closest_known_one(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, "max_opening = 0.08", "max_openning = 0.08")
    _fails(path, "gripper.max_openning", "unknown key", "did you mean 'max_opening'")


def test_a_missing_key(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, "tcp_depth = 0.1034", "")
    _fails(path, "gripper.tcp_depth", "missing")


def test_a_missing_urdf(tmp_path: Path) -> None:
    path = _panda_with(
        tmp_path,
        'urdf = "package:example-robot-data/robots/panda_description/urdf/panda.urdf"',
        'urdf = "no/such.urdf"',
    )
    _fails(path, "arm.urdf", "no such file", str(tmp_path / "no/such.urdf"))


def test_a_package_that_is_not_installed(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, "package:example-robot-data/", "package:no-such-package-x/")
    _fails(path, "arm.urdf", "'no-such-package-x' is not installed")


def test_a_tip_link_not_on_the_chain(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, 'base_link = "panda_link0"', 'base_link = "panda_link3"')
    path.write_text(
        path.read_text().replace('tip_link = "panda_link8"', 'tip_link = "panda_link1"')
    )
    _fails(path, "arm.tip_link", "'panda_link1' is not on a chain below 'panda_link3'")


def test_a_link_the_urdf_lacks(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, 'tip_link = "panda_link8"', 'tip_link = "panda_link88"')
    _fails(path, "arm.tip_link", "no link 'panda_link88'")


def test_a_ready_pose_outside_the_limits(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, "-2.356194, 0.0", "0.5, 0.0")
    _fails(path, "arm.ready", "panda_joint4 = 0.5")


def test_a_mount_that_puts_the_tcp_behind_the_flange(tmp_path: Path) -> None:
    path = _panda_with(
        tmp_path,
        "rpy = [0.0, 0.0, -0.7853981633974483]",
        "rpy = [3.141592653589793, 0.0, 0.0]",
    )
    _fails(path, "arm.mount", "behind the flange")


def test_a_missing_collision_mesh(tmp_path: Path) -> None:
    robot = resolve_robot("panda")
    text = robot.arm.urdf.read_text().replace(
        "package://example-robot-data/robots/panda_description/meshes/collision/link3.stl",
        "meshes/gone.stl",
    )
    copied = _write(tmp_path, text, "panda.urdf")
    path = _panda_with(
        tmp_path,
        'urdf = "package:example-robot-data/robots/panda_description/urdf/panda.urdf"',
        'urdf = "panda.urdf"',
    )
    message = _fails(path, "arm.urdf", "'panda_link3'", "collision mesh missing")
    assert str(copied.parent / "meshes/gone.stl") in message


def test_a_finger_joint_the_urdf_lacks(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, 'name = "panda_finger_joint1"', 'name = "finger_a"')
    _fails(path, "gripper.joints[0].name", "no movable joint 'finger_a'")


def test_a_mimic_of_an_unknown_joint(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, 'mimic = "panda_finger_joint1"', 'mimic = "panda_finger_joint9"')
    _fails(path, "gripper.joints[1].mimic", "not an actuated joint")


def test_bad_toml(tmp_path: Path) -> None:
    _fails(_write(tmp_path, "[arm\nurdf = 1"), "not valid TOML")


def test_a_wrong_kind_of_value(tmp_path: Path) -> None:
    path = _panda_with(tmp_path, "closing_force = 40.0", 'closing_force = "strong"')
    _fails(path, "gripper.closing_force", "must be a number")


def test_a_gripper_made_of_boxes_loads_from_its_description_alone(tmp_path: Path) -> None:
    arm = PANDA[: PANDA.index("[gripper]")]
    robot = load_robot(_write(tmp_path, arm + BOX_GRIPPER))
    assert robot.gripper.urdf is None and robot.gripper.max_opening == 0.14
    assert robot.gripper.opening_curve == ((0.0, 0.0), (0.14, 0.07))
    assert robot.gripper.tcp_curve == ((0.0, 0.15), (0.14, 0.15))  # parallel: no rise
    assert robot.tcp_in_base() == pytest.approx((0.0, 0.0, 0.16))


def test_an_opening_curve_with_the_pads_depth(tmp_path: Path) -> None:
    arm = PANDA[: PANDA.index("[gripper]")]
    curve = "opening_curve = [[0.0, 0.0, 0.165], [0.07, 0.035, 0.16], [0.14, 0.07, 0.15]]\n"
    robot = load_robot(
        _write(
            tmp_path, arm + BOX_GRIPPER.replace("[[gripper.joints]]", curve + "[[gripper.joints]]")
        )
    )
    assert robot.gripper.opening_curve == ((0.0, 0.0), (0.07, 0.035), (0.14, 0.07))
    assert robot.gripper.tcp_curve == ((0.0, 0.165), (0.07, 0.16), (0.14, 0.15))


def test_an_opening_curve_whose_depth_is_not_the_tcp_s_fully_open(tmp_path: Path) -> None:
    arm = PANDA[: PANDA.index("[gripper]")]
    curve = "opening_curve = [[0.0, 0.0, 0.165], [0.14, 0.07, 0.151]]\n"
    path = _write(
        tmp_path, arm + BOX_GRIPPER.replace("[[gripper.joints]]", curve + "[[gripper.joints]]")
    )
    _fails(path, "gripper.opening_curve", "end at tcp_depth")


def test_an_opening_curve_with_rows_of_two_lengths(tmp_path: Path) -> None:
    arm = PANDA[: PANDA.index("[gripper]")]
    curve = "opening_curve = [[0.0, 0.0, 0.165], [0.14, 0.07]]\n"
    _fails(
        _write(
            tmp_path, arm + BOX_GRIPPER.replace("[[gripper.joints]]", curve + "[[gripper.joints]]")
        ),
        "gripper.opening_curve",
        "must be a list",
    )


def test_resolving_names_and_files(tmp_path: Path) -> None:
    panda = resolve_robot("panda")
    assert resolve_robot(panda) is panda and resolve_robot(panda.source) is panda
    with pytest.raises(RobotError, match=re.escape("unknown robot 'pandas'")):
        resolve_robot("pandas")
    with pytest.raises(RobotError, match="no such robot description"):
        resolve_robot(str(tmp_path / "mine.toml"))
