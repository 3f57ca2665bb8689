"""execution.reach for every shipped robot: the chain from the description, its ready pose and
limits, grasps it reaches and grasps it cannot, and arms the kinematics cannot model."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

from gracelang.context import Context
from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import arm_for, load_arm
from gracelang.errors import BackendError
from gracelang.geometry import se3
from gracelang.robots import ArmJoint, resolve_robot, shipped_names


def _grasps_near_ready(name: str, n: int, seed: int) -> torch.Tensor:
    """World grasps (n, 4, 4) at random configurations within 0.4 rad of the ready pose, on a
    base moved and turned in the world."""
    arm = arm_for(name, "execution.reach")
    gen = torch.Generator().manual_seed(seed)
    q = arm.q_ready + 0.4 * (
        2 * torch.rand(n, arm.chain.dof, generator=gen, dtype=torch.float64) - 1
    )
    q = torch.minimum(torch.maximum(q, arm.chain.lower), arm.chain.upper)
    T_world_base = se3.exp(torch.tensor([0.3, -0.2, 0.1, 0.0, 0.0, 0.5], dtype=torch.float64))
    return T_world_base @ kinematics.fk(arm.chain, q) @ se3.inverse(arm.T_grasp_base[None])


@pytest.mark.parametrize("name", shipped_names())
def test_the_chain_is_the_description_s(name):
    robot = resolve_robot(name)
    arm = load_arm(robot)
    assert arm.chain.dof == robot.arm.dof in (6, 7)
    assert arm.ready == robot.arm.ready
    assert arm.chain.lower.tolist() == [j.lower for j in robot.arm.joints]
    assert arm.chain.upper.tolist() == [j.upper for j in robot.arm.joints]
    assert arm_for(name, "execution.reach") is arm  # built once


@pytest.mark.parametrize("name", shipped_names())
def test_grasps_near_the_ready_pose_are_reached_and_far_ones_are_not(name):
    T_world_base = se3.exp(torch.tensor([0.3, -0.2, 0.1, 0.0, 0.0, 0.5], dtype=torch.float64))
    context = Context(T_world_base=T_world_base.numpy(), robot=name)
    grasps = _grasps_near_ready(name, 40, seed=0)
    far = grasps.clone()
    far[:, :3, 3] += torch.tensor([3.0, 0.0, 0.0], dtype=torch.float64)
    p = torch.sigmoid(ReachCriterion().logits(torch.cat([grasps, far]), context))
    assert (p[:40] > 0.5).float().mean() >= 0.9
    assert (p[40:] < 0.5).all()


def test_a_joint_the_kernel_does_not_model_is_an_error_naming_the_robot():
    panda = resolve_robot("panda")
    finger = ArmJoint("panda_finger_joint1", "prismatic", 0.0, 0.04, 0.2, 20.0)
    arm = dataclasses.replace(
        panda.arm, joints=(*panda.arm.joints, finger), ready=(*panda.arm.ready, 0.0)
    )
    odd = dataclasses.replace(panda, name="panda_with_a_finger", arm=arm)
    with pytest.raises(BackendError, match=r"panda_with_a_finger.*panda_finger_joint1 \(PY\)"):
        arm_for(odd, "execution.reach")


def test_a_robot_without_a_description_is_a_backend_error():
    context = Context(robot="no_such_robot")
    with pytest.raises(BackendError, match=r"execution\.reach: unknown robot 'no_such_robot'"):
        ReachCriterion().logits(torch.eye(4, dtype=torch.float64)[None], context)


def test_targets_are_the_gripper_base_in_the_grasp_frame():
    from gracelang.geometry.gripper import gripper_model

    for name in shipped_names():
        assert np.array_equal(
            load_arm(resolve_robot(name)).T_grasp_base.numpy(), gripper_model(name).T_grasp_base
        )


def test_a_context_from_arrays_takes_a_robot_object():
    robot = resolve_robot("ur5e_2f85")
    context = Context.from_arrays(robot=robot)
    assert context.robot == "ur5e_2f85" and context.robot_description is robot
    p = torch.sigmoid(ReachCriterion().logits(_grasps_near_ready("ur5e_2f85", 5, 1), context))
    assert p.shape == (5,)
