"""One URDF that PyBullet loads for a robot description: the arm with the gripper on its flange.

The arm's URDF and the gripper's are read as XML; the gripper's links and joints are added under
the arm's `tip_link` through a fixed joint at the description's mount, every mesh path is made
absolute (the file is written elsewhere than either URDF), and a gripper name that the arm also
uses (both name a link `base_link`) gets the prefix `gripper_`. `names` maps the gripper's own
names to those of the combined file. PyBullet ignores `<mimic>`: the sim robot ties the mimic
joints to the actuated one itself (gracelang.sim.described).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from gracelang.robots import Robot
from gracelang.robots.packages import package_folder
from gracelang.robots.urdf import read_text

PREFIX = "gripper_"
MOUNT_JOINT = "gracelang_gripper_mount"
MASS, INERTIA = 1e-3, 1e-8  # [kg], [kg m²] of a link the URDF gives no inertial


@dataclass(frozen=True)
class CombinedUrdf:
    """The written file, the gripper's names in it, and the arm joints' acceleration limits
    where the arm's URDF gives them (`drake:acceleration`, else None) [rad/s²]."""

    path: Path
    names: dict[str, str]  # a gripper link or joint name -> its name in `path`
    accelerations: dict[str, float]


def _read(path: Path) -> ET.Element:
    return ET.fromstring(read_text(path))


def _absolute(filename: str, urdf: Path) -> str:
    if filename.startswith("package://"):
        name, _, rest = filename[len("package://") :].partition("/")
        return str(package_folder(name, f"{urdf}: mesh {filename}") / rest)
    if filename.startswith("file://"):
        return filename[len("file://") :]
    return str((urdf.parent / filename).resolve())


def _fix_meshes(root: ET.Element, urdf: Path) -> None:
    for mesh in root.iter("mesh"):
        mesh.set("filename", _absolute(mesh.get("filename", ""), urdf))


def _mount_joint(robot: Robot, child: str) -> ET.Element:
    T = robot.arm.T_flange_gripper
    roll = math.atan2(T[2][1], T[2][2])
    pitch = math.asin(max(-1.0, min(1.0, -T[2][0])))
    yaw = math.atan2(T[1][0], T[0][0])
    joint = ET.Element("joint", name=MOUNT_JOINT, type="fixed")
    ET.SubElement(joint, "parent", link=robot.arm.tip_link)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(
        joint,
        "origin",
        xyz=" ".join(repr(T[i][3]) for i in range(3)),
        rpy=f"{roll!r} {pitch!r} {yaw!r}",
    )
    return joint


def _add_inertial(link: ET.Element) -> None:
    """A frame link without `<inertial>` gets MASS [kg]: PyBullet would give it 1 kg and a
    unit inertia, which on a finger pad or the flange changes the dynamics."""
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "mass", value=repr(MASS))
    ET.SubElement(
        inertial, "inertia", ixx=repr(INERTIA), iyy=repr(INERTIA), izz=repr(INERTIA),
        ixy="0", ixz="0", iyz="0",
    )  # fmt: skip


def write_combined_urdf(robot: Robot, folder: Path) -> CombinedUrdf:
    """Write `<name>_sim.urdf` into `folder` (the description's gripper must have a URDF)."""
    gripper = robot.gripper
    if gripper.urdf is None or gripper.base_link is None:
        raise ValueError(f"{robot.name}: the gripper has no URDF to simulate")
    arm = _read(robot.arm.urdf)
    _fix_meshes(arm, robot.arm.urdf)
    accelerations = {
        j.get("name", ""): float(limit.get("drake_acceleration", "nan"))
        for j in arm.findall("joint")
        if (limit := j.find("limit")) is not None and limit.get("drake_acceleration")
    }
    taken = {e.get("name", "") for e in (*arm.findall("link"), *arm.findall("joint"))}
    if gripper.urdf.resolve() == robot.arm.urdf.resolve():  # the hand is in the arm's URDF
        names = {e.get("name", ""): e.get("name", "") for e in arm.iter() if e.get("name")}
    else:
        hand = _read(gripper.urdf)
        _fix_meshes(hand, gripper.urdf)
        names = {}
        for element in (*hand.findall("link"), *hand.findall("joint")):
            name = element.get("name", "")
            names[name] = PREFIX + name if name in taken else name
            element.set("name", names[name])
        for tag in ("parent", "child"):
            for e in hand.iter(tag):
                e.set("link", names.get(e.get("link", ""), e.get("link", "")))
        for e in hand.iter("mimic"):
            e.set("joint", names.get(e.get("joint", ""), e.get("joint", "")))
        for element in (*hand.findall("link"), *hand.findall("joint")):
            arm.append(element)
        arm.append(_mount_joint(robot, names[gripper.base_link]))
    for e in arm.findall("transmission"):
        arm.remove(e)
    for link in arm.findall("link"):
        if link.find("inertial") is None:
            _add_inertial(link)
    path = folder / f"{robot.name}_sim.urdf"
    ET.ElementTree(arm).write(path, encoding="unicode")
    return CombinedUrdf(path, names, accelerations)


def write_gripper_urdf(robot: Robot, folder: Path) -> Path:
    """Write `<name>_gripper.urdf` into `folder` (once: a floating hand rebuilt per trial reuses
    it): the gripper's `base_link` and every link below it alone, with absolute mesh paths and
    the same names."""
    gripper = robot.gripper
    if gripper.urdf is None or gripper.base_link is None:
        raise ValueError(f"{robot.name}: the gripper has no URDF to simulate")
    path = folder / f"{robot.name}_gripper.urdf"
    if path.exists():
        return path
    source = _read(gripper.urdf)
    _fix_meshes(source, gripper.urdf)
    joints = source.findall("joint")
    keep, grown = {gripper.base_link}, True
    while grown:  # the links below base_link, through any joint
        below = {
            child.get("link", "")
            for j in joints
            if (parent := j.find("parent")) is not None
            and (child := j.find("child")) is not None
            and parent.get("link") in keep
        }
        grown, keep = not below <= keep, keep | below
    hand = ET.Element("robot", name=f"{robot.name}_gripper")
    base = next(link for link in source.findall("link") if link.get("name") == gripper.base_link)
    hand.append(base)  # the root first: PyBullet's base is the first link without a parent
    for link in source.findall("link"):
        if link.get("name") in keep and link is not base:
            hand.append(link)
    for j in joints:
        child = j.find("child")
        if child is not None and child.get("link") in keep - {gripper.base_link}:
            hand.append(j)
    for link in hand.findall("link"):
        if link.find("inertial") is None:
            _add_inertial(link)
    ET.ElementTree(hand).write(path, encoding="unicode")
    return path
