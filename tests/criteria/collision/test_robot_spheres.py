"""collision.robot for every shipped robot: spheres fitted to the chain's collision meshes,
cached by the arm's content hash, enclosing the meshes; an obstacle on the arm is seen."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from gracelang.context import Context
from gracelang.criteria.collision import robot_spheres
from gracelang.criteria.collision.robot import RobotCollision
from gracelang.criteria.execution import kinematics
from gracelang.criteria.execution.robot import load_arm
from gracelang.criteria.execution.warm_start import store_for
from gracelang.geometry import se3
from gracelang.robots import file_hash, resolve_robot

OTHERS = ("ur5e_2f85", "xarm7_2f85")  # the Panda's spheres ship (test_robot_collision.py)


def no_fitting(robot):
    raise AssertionError(f"{robot.name}'s spheres were fitted, not read")


@pytest.mark.parametrize("name", OTHERS)
def test_shipped_robots_spheres_ship_and_enclose_the_chain_s_meshes(name, monkeypatch):
    from gracelang.criteria.collision.fit_arm_spheres import chain_meshes

    robot = resolve_robot(name)
    monkeypatch.setattr(robot_spheres, "fit_robot", no_fitting)
    robot_spheres.for_robot.cache_clear()
    spheres = robot_spheres.for_robot(robot)
    shipped = robot_spheres.FITTED / f"{file_hash(robot, 'arm')}.json"
    assert json.loads(shipped.read_text())["order"] == [j.name for j in robot.arm.joints]
    meshes = chain_meshes(robot)
    assert sum(len(v) for v in meshes.values()) >= robot.arm.dof - 1  # meshes were found
    for k, pieces in enumerate(meshes.values()):
        if not pieces:
            continue
        points = torch.from_numpy(np.concatenate(pieces))
        mine = spheres.link == k
        gap = (points[:, None] - spheres.centres[mine][None]).norm(dim=-1) - spheres.radii[mine]
        assert gap.min(1).values.max() <= 0.0, f"{name} link {k}: a vertex outside the spheres"


@pytest.mark.slow
def test_an_arm_without_shipped_spheres_is_fitted_once_and_cached(tmp_path, monkeypatch):
    """The fitter remakes the shipped spheres, so they are what it fits for these models."""
    robot = resolve_robot("ur5e_2f85")
    shipped = json.loads((robot_spheres.FITTED / f"{file_hash(robot, 'arm')}.json").read_text())
    monkeypatch.setattr(robot_spheres, "FITTED", tmp_path / "none")
    monkeypatch.setenv("GRACELANG_CACHE", str(tmp_path / "cache"))
    robot_spheres.for_robot.cache_clear()
    try:
        fitted = robot_spheres.for_robot(robot)
        cached = robot_spheres.cache_dir() / f"{file_hash(robot, 'arm')}.json"
        assert json.loads(cached.read_text())["links"] == shipped["links"]
        monkeypatch.setattr(robot_spheres, "fit_robot", no_fitting)
        robot_spheres.for_robot.cache_clear()
        again = robot_spheres.for_robot(robot)  # read from the cache
        assert torch.equal(again.centres, fitted.centres)
    finally:
        robot_spheres.for_robot.cache_clear()


@pytest.mark.parametrize("name", OTHERS)
def test_an_obstacle_on_the_arm_is_seen_and_an_empty_scene_is_clear(name):
    """And with `free_arm`, another branch of the IK keeps the arm clear of the one point."""
    robot = resolve_robot(name)
    arm = load_arm(robot)
    q = arm.q_ready[None]
    T_hand = kinematics.fk(arm.chain, q)
    grasps = T_hand @ se3.inverse(arm.T_grasp_base[None])
    spheres = robot_spheres.for_robot(robot)
    R, t = kinematics.link_frames(arm.chain, q)
    middle = spheres.link == arm.chain.dof // 2  # a sphere on the arm's middle link
    centre = (R[0, spheres.link[middle][0]] @ spheres.centres[middle][0]) + t[
        0, spheres.link[middle][0]
    ]
    criterion = RobotCollision(free_arm=False, pregrasp=0.0)  # the arm at q itself
    logits = []
    for cloud in (None, centre.numpy()[None] + np.zeros((10, 3))):
        context = Context(environment_points=cloud, robot=name)
        store_for(context.cache, arm.chain.dof).add(T_hand, q, torch.ones(1, dtype=torch.bool))
        logits.append(float(criterion.logits(grasps, context)[0]))
        if cloud is not None:
            free = RobotCollision(pregrasp=0.0).logits(grasps, context)
    assert logits[0] > 0 > logits[1]
    assert float(free[0]) > 0
