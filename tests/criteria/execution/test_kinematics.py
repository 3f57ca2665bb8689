"""The torch chain against Pinocchio, and the grasp-frame convention on the URDF."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import torch

from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.robot import find_panda_urdf, load_arm, load_panda
from gracelang.errors import BackendUnavailableError
from gracelang.geometry.gripper import FINGER_MOUNT, MAX_OPENING, T_GRASP_PANDA_HAND, TCP_OFFSET
from gracelang.robots import resolve_robot, shipped_names


@pytest.mark.parametrize("name", shipped_names())
def test_fk_and_jacobian_match_pinocchio(name):
    """The chain ends at the gripper's base: the flange (`tip_link`) placed by the mount."""
    robot = resolve_robot(name)
    arm = load_arm(robot)
    model = pin.Model(arm.model)
    tip = model.frames[model.getFrameId(robot.arm.tip_link)]
    mount = pin.SE3(np.array(robot.arm.T_flange_gripper))
    frame = model.addFrame(
        pin.Frame("gripper_base", tip.parentJoint, tip.placement * mount, pin.FrameType.OP_FRAME)
    )
    data = model.createData()
    rng = np.random.default_rng(0)
    q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit, (20, arm.chain.dof))
    T, J = kinematics.fk_and_local_jacobian(arm.chain, torch.from_numpy(q))
    for i in range(len(q)):
        pin.framesForwardKinematics(model, data, q[i])
        ref_J = pin.computeFrameJacobian(model, data, q[i], frame, pin.LOCAL)
        assert np.allclose(T[i].numpy(), data.oMf[frame].homogeneous, atol=1e-9)
        assert np.allclose(J[i].numpy(), ref_J, atol=1e-9)


def test_grasp_frame_convention_on_the_urdf():
    """Rz(-π/2): grasp +x is the fingers' closing axis, +z the approach, TCP at 0.1034 m."""
    urdf = find_panda_urdf()
    model = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(urdf.parents[4])])[0]
    data = model.createData()
    q = pin.neutral(model)
    q[:7] = load_panda().q_ready.numpy()

    def frame(name: str, opening: float) -> np.ndarray:
        q[7:9] = opening / 2
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[model.getFrameId(name)].homogeneous.copy()

    T_world_hand = frame("panda_hand", 0.0)
    T_world_grasp = T_world_hand @ np.linalg.inv(T_GRASP_PANDA_HAND)
    # a box between the fingers: the left finger moves away along +x of the grasp frame
    left_open, left_closed = frame("panda_leftfinger", MAX_OPENING), frame("panda_leftfinger", 0.0)
    travel = T_world_grasp[:3, :3].T @ (left_open[:3, 3] - left_closed[:3, 3])
    assert np.allclose(travel, [MAX_OPENING / 2, 0.0, 0.0], atol=1e-12)
    tcp = np.linalg.inv(T_world_grasp) @ frame("panda_hand_tcp", 0.0)
    assert np.allclose(tcp[:3, 3], [0.0, 0.0, TCP_OFFSET], atol=1e-12)


def test_missing_urdf_is_reported_with_a_hint(monkeypatch):
    from gracelang.criteria.execution import robot

    monkeypatch.setattr(robot, "_share_dirs", lambda: [])
    with pytest.raises(BackendUnavailableError, match="example-robot-data"):
        robot.find_panda_urdf()


def test_manipulability_is_zero_at_a_rank_deficient_jacobian_with_finite_gradient():
    J = torch.zeros(1, 6, 7, dtype=torch.float64)
    J[0, :5, :5] = torch.eye(5)
    J.requires_grad_(True)
    omega = kinematics.manipulability(J)
    omega.sum().backward()
    assert omega.item() < 1e-5 and torch.isfinite(J.grad).all()


def test_a_grasp_closing_on_a_box_puts_the_pads_on_its_faces():
    """A 4 cm box along world y, grasped from above: the URDF fingers at 4 cm touch its faces."""
    urdf = find_panda_urdf()
    model = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(urdf.parents[4])])[0]
    data = model.createData()
    box_center, half_width = np.array([0.5, 0.1, 0.2]), 0.02
    T_world_grasp = np.eye(4)
    T_world_grasp[:3, :3] = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]  # x→y, z down
    T_world_grasp[:3, 3] = box_center - T_world_grasp[:3, 2] * TCP_OFFSET  # TCP at the centre
    T_world_hand = T_world_grasp @ T_GRASP_PANDA_HAND
    # place the URDF so that its panda_hand frame lands on T_world_hand, fingers 2 cm out each
    q = pin.neutral(model)
    q[:7] = load_panda().q_ready.numpy()
    q[7:9] = half_width
    pin.framesForwardKinematics(model, data, q)
    T_world_urdf_hand = data.oMf[model.getFrameId("panda_hand")].homogeneous
    align = T_world_hand @ np.linalg.inv(T_world_urdf_hand)
    for name, side in (("panda_leftfinger", 1.0), ("panda_rightfinger", -1.0)):
        pad = (align @ data.oMf[model.getFrameId(name)].homogeneous)[:3, 3]
        tip = pad + T_world_grasp[:3, 2] * (TCP_OFFSET - FINGER_MOUNT)  # mount -> TCP
        assert np.allclose(tip, box_center + side * half_width * np.array([0, 1.0, 0]), atol=1e-9)


def test_compiled_link_frames_are_the_torch_ones():
    from gracelang.criteria.execution import ik_dls

    panda = load_panda()
    gen = torch.Generator().manual_seed(2)
    q = panda.q_ready + torch.randn(50, 7, generator=gen, dtype=torch.float64)
    R, t = kinematics.link_frames(panda.chain, q)
    R_kernel, t_kernel = ik_dls.link_frames(panda.chain, q)
    assert np.allclose(R_kernel, R.numpy(), atol=1e-12)
    assert np.allclose(t_kernel, t.numpy(), atol=1e-12)
