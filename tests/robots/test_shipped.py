"""Every shipped robot's arm loads with Pinocchio, and its chain is the one its description read."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from gracelang.robots import resolve_robot, shipped_names
from gracelang.robots.urdf import package_dirs

pin = pytest.importorskip("pinocchio")


@pytest.mark.parametrize("name", shipped_names())
def test_the_arm_loads_with_pinocchio_and_its_chain_is_the_description_s(name: str) -> None:
    robot = resolve_robot(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dirs = [str(d) for d in package_dirs(robot.arm.urdf)]
        full, collision, _ = pin.buildModelsFromUrdf(str(robot.arm.urdf), dirs)
    assert full.existFrame(robot.arm.base_link) and full.existFrame(robot.arm.tip_link)
    assert collision.ngeoms > 0
    arm_joints = [j.name for j in robot.arm.joints]
    others = [full.getJointId(n) for n in full.names[1:] if n not in arm_joints]
    model = pin.buildReducedModel(full, others, pin.neutral(full))
    assert list(model.names[1:]) == arm_joints
    assert np.allclose(model.lowerPositionLimit, [j.lower for j in robot.arm.joints])
    assert np.allclose(model.upperPositionLimit, [j.upper for j in robot.arm.joints])
    tip = model.frames[model.getFrameId(robot.arm.tip_link)]
    assert tip.parentJoint == model.njoints - 1  # the tip hangs off the chain's last joint
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.array(robot.arm.ready))
    approach = data.oMf[model.getFrameId(robot.arm.tip_link)].rotation[:, 2]
    assert approach @ [0.0, 0.0, -1.0] > 0.99  # the ready pose points the tool down


def test_the_robots_with_a_2f85_share_its_description() -> None:
    assert resolve_robot("xarm7_2f85").gripper == resolve_robot("ur5e_2f85").gripper
