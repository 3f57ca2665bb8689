"""Timed trajectories: TOPP-RA timing within the limits, the record's round trip and ROS export,
and a trial's trajectory checked as every `trajectory.json` must be: within the limits,
continuous, ending where the arm ended, and collision-free re-checked at 5 mm."""

from __future__ import annotations

import json

import numpy as np
import pybullet as pb
import pytest

from gracelang.sim import (
    CATEGORIES,
    DISTURBED,
    PLANNED,
    SUCCESS,
    SimError,
    execute_grasp,
    plan_grasp,
    reference_grasps,
)
from gracelang.sim.armsearch import TARGET_PENETRATION, ArmSearch
from gracelang.sim.motion.assemble import EXTRACT_SPEED
from gracelang.sim.motion.limits import PANDA_ACCELERATION, SCALE, JointLimits
from gracelang.sim.motion.timing import time_curve, time_line
from gracelang.sim.motion.trajectory import Trajectory
from gracelang.sim.motion.verify import discontinuities, first_collision, limit_violations

LIMITS = JointLimits(
    tuple(f"panda_joint{i}" for i in range(1, 8)),
    np.full(7, -3.0),
    np.full(7, 3.0),
    SCALE * np.array([2.175] * 4 + [2.61] * 3),
    SCALE * np.array(PANDA_ACCELERATION),
)


def test_a_line_is_timed_within_the_limits_and_stays_on_the_line():
    a, b = np.zeros(7), np.array([1.5, -0.5, 0.3, -1.0, 0.2, 0.5, 2.0])
    times, q, qd = time_line(a, b, LIMITS, rate=100.0)
    assert np.array_equal(q[0], a) and np.array_equal(q[-1], b)
    assert not qd[0].any() and not qd[-1].any()
    s = (q - a) @ (b - a) / ((b - a) @ (b - a))
    assert np.abs(q - (a + s[:, None] * (b - a))).max() < 1e-9
    assert np.abs(qd).max(axis=0).max() <= LIMITS.velocity.max() + 1e-9
    acceleration = np.abs(np.diff(qd, axis=0)) / np.diff(times)[:, None]
    assert (acceleration <= LIMITS.acceleration * 1.02).all()
    assert np.isclose((np.abs(qd) / LIMITS.velocity).max(), 1.0, atol=0.01)  # as fast as allowed


def test_a_hand_line_keeps_under_its_speed():
    steps = np.linspace(0.5, 1.0, 7) * 0.01
    waypoints = np.vstack([np.zeros(7), np.cumsum(np.tile(steps, (15, 1)), axis=0)])
    distance = np.linspace(0.0, 0.15, 16)
    times, q, _ = time_curve(waypoints, LIMITS, 100.0, distance, hand_speed=0.2)
    assert times[-1] >= 0.15 / 0.2  # no faster than the hand's speed allows
    assert np.array_equal(q[-1], waypoints[-1])


def test_the_record_round_trips_and_exports_as_a_joint_trajectory():
    times, q, qd = time_line(np.zeros(7), np.full(7, 0.4), LIMITS, rate=100.0)
    from gracelang.sim.motion.trajectory import Segment

    trajectory = Trajectory(LIMITS.names, times, q, qd, (Segment("transit", 0.0, times[-1]),))
    again = Trajectory.from_json(json.loads(json.dumps(trajectory.to_json())))
    assert again.joint_names == trajectory.joint_names
    assert [(s.name, s.gripper) for s in again.segments] == [("transit", "open")]
    assert again.segments[0].end == pytest.approx(times[-1], abs=1e-6)
    assert np.allclose(again.q, q, atol=1e-6) and np.allclose(again.times, times, atol=1e-6)
    assert np.allclose(trajectory.at(times[3]), q[3])
    message = trajectory.joint_trajectory()
    assert message["joint_names"] == list(LIMITS.names)
    last = message["points"][-1]
    assert last["time_from_start"]["sec"] + last["time_from_start"]["nanosec"] * 1e-9 == (
        pytest.approx(times[-1], abs=1e-8)
    )
    with pytest.raises(ValueError, match=r"gracelang\.trajectory"):
        Trajectory.from_json({"format": "other"})


def link_origins(robot, client):
    def points(q):
        robot.set_arm(q)
        states = pb.getLinkStates(robot.body, list(range(11)), physicsClientId=client)
        return np.array([s[4] for s in states])

    return points


def check_trial(world, T, target):
    """The checks every trajectory.json gets, on one trial's: returns the trajectory."""
    outcome = execute_grasp(world, T, target, keep_final_state=True)
    assert outcome.category == SUCCESS, outcome.detail
    trajectory = Trajectory.from_json(json.loads(json.dumps(outcome.trajectory.to_json())))
    robot = world.robot
    final = robot.arm_q()
    world.mark_dirty()
    assert [s.name for s in trajectory.segments] == [
        "transit", "approach", "close", "extract", "hold",
    ]  # fmt: skip
    assert limit_violations(trajectory, robot.limits) == []
    assert discontinuities(trajectory, robot.limits) == []
    assert np.allclose(trajectory.q[0], robot.home, atol=1e-6)
    assert np.abs(final - trajectory.q[-1]).max() < 0.05  # the arm ended where it was sent
    world.reset()
    search = ArmSearch(world, world.objects[target].body, np.random.default_rng(0), "extract")

    def is_free(segment, q):
        robot.set_arm(q)
        if segment in ("transit", "approach"):  # the open hand may graze the target
            return search.collision(allow_target=TARGET_PENETRATION) is None
        return search.collision(allow_target=None) is None  # the hand holds the target

    assert first_collision(trajectory, is_free, link_origins(robot, world.client), 0.005) is None
    world.mark_dirty()
    return trajectory


def test_a_trials_trajectory_passes_every_check(worlds):
    world = worlds("diner")
    T = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
    trajectory = check_trial(world, T, "spatula")
    extract = trajectory.segment("extract")
    assert extract.gripper == "close" and trajectory.segment("transit").gripper == "open"
    assert extract.end - extract.start >= 0.15 / EXTRACT_SPEED  # 15 cm at the hand's speed


@pytest.mark.slow
@pytest.mark.parametrize("scene, target", [("shelf", "mug"), ("box", "screwdriver")])
def test_trajectories_on_the_other_scenes_pass_every_check(worlds, scene, target):
    world = worlds(scene)
    for T in reference_grasps(scene, target, world.object_pose(target))[:2]:
        check_trial(world, T, target)


def test_tracked_motion_follows_the_trajectory_to_the_grasp(worlds):
    world = worlds("diner")
    T = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
    outcome = execute_grasp(world, T, "spatula", motion="tracked")
    assert outcome.category == SUCCESS, outcome.detail
    assert "track" in outcome.timings
    with pytest.raises(SimError, match="kinematic, tracked"):
        execute_grasp(world, T, "spatula", motion="teleported")


def test_a_planned_motion_is_the_one_a_trial_runs(worlds):
    world = worlds("diner")
    T = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
    planned = plan_grasp(world, T, "spatula", seed=3)
    assert planned.category == PLANNED and not planned.success
    executed = execute_grasp(world, T, "spatula", seed=3)
    assert planned.trajectory is not None and executed.trajectory is not None
    assert planned.trajectory.to_json() == executed.trajectory.to_json()
    below = T.copy()
    below[2, 3] -= 0.5  # inside the table: no IK to a free arm, so no motion
    failed = plan_grasp(world, below, "spatula")
    assert failed.trajectory is None and failed.category != PLANNED


def test_an_object_moved_before_the_close_is_disturbed():
    from gracelang.sim.execute import _disturbed

    still = {"mug": np.eye(4), "bowl": np.eye(4)}
    pushed = {"mug": np.eye(4), "bowl": np.eye(4)}
    pushed["mug"][:3, 3] = [0.02, 0.0, 0.0]
    turned = {"mug": np.eye(4), "bowl": np.diag([1.0, -1.0, -1.0, 1.0])}
    assert _disturbed(still, still, "mug") is None
    assert "pushed the target mug (2.0 cm" in _disturbed(still, pushed, "mug")
    assert "knocked bowl (0.0 cm, 180°)" in _disturbed(still, turned, "mug")
    assert DISTURBED in CATEGORIES


def test_the_run_folder_lists_each_trajectory_and_its_ros_export(tmp_path):
    import yaml

    from gracelang.artifacts import RunReport
    from gracelang.artifacts.folder import RunFolder
    from gracelang.artifacts.trajectories import save_trajectory
    from gracelang.sim.motion.trajectory import Segment

    times, q, qd = time_line(np.zeros(7), np.full(7, 0.3), LIMITS, rate=100.0)
    trajectory = Trajectory(LIMITS.names, times, q, qd, (Segment("transit", 0.0, times[-1]),))
    report = RunReport(
        rules="r.grace", spec_hash="0", scene="shelf", target="mug", seed=0, method="grace",
        params={},
    )  # fmt: skip
    folder = RunFolder(tmp_path / "run")
    save_trajectory(folder, report, 3, trajectory)
    report.write(folder)
    final = folder.publish()
    files = json.loads((final / "report.json").read_text())["files"]
    assert files["trajectory 3"] == str(final / "trajectories" / "rank-003.json")
    record = json.loads((final / "trajectories" / "rank-003.json").read_text())
    assert Trajectory.from_json(record).joint_names == LIMITS.names
    ros = yaml.safe_load((final / "trajectories" / "rank-003-ros.yaml").read_text())
    assert len(ros["points"]) == len(times) and ros["joint_names"] == list(LIMITS.names)
    assert files["trajectory 3 (ros)"].endswith("rank-003-ros.yaml")
