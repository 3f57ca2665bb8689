"""Executing a grasp with the Panda: IK, planned motion to the pre-grasp, approach, close, lift.

Transit and approach are kinematic (teleported along collision-checked paths, so nothing is pushed
on the way in); closing, lifting and holding are simulated dynamics. Each trial starts from the
world's saved state and cannot take a batch down: PyBullet errors become `sim_error` outcomes.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import T_GRASP_PANDA_HAND
from gracelang.sim import planner
from gracelang.sim.outcome import GRASP_FAILURE, ROBOT_ERROR, SIM_ERROR, SUCCESS, TrialOutcome
from gracelang.sim.robot import FINGER_LINKS, Panda
from gracelang.sim.world import World

PREGRASP = 0.05  # [m] behind the grasp along its approach axis
LIFT = 0.15  # [m]
CLOSE_FORCE = 40.0  # [N] per finger
APPROACH_STEPS = 10
CLOSE_STEPS, LIFT_STEPS, HOLD_STEPS = 60, 180, 60  # at 240 Hz
TARGET_PENETRATION = 0.003  # [m] the open hand may graze the target this deep on approach
OBSTACLE_PENETRATION = 0.001  # [m]
HELD_DISTANCE = 0.005  # [m] object within this of both fingers counts as held


def translate(T: np.ndarray, offset) -> np.ndarray:
    """T · Trans(offset): move a pose along its own axes."""
    D = np.eye(4)
    D[:3, 3] = offset
    return T @ D


class _Trial:
    """One grasp trial's state; methods are its phases, each returning a failure or None."""

    def __init__(self, world: World, target: str, seed: int):
        assert world.robot is not None, "execute_grasp needs a world built with the robot"
        self.world, self.robot = world, world.robot
        self.client = world.client
        self.target_name = target
        self.target = world.objects[target].body
        self.others = world.obstacle_bodies(exclude=(self.target,))
        self.rng = np.random.default_rng(seed)
        self.timings: dict[str, float] = {}

    def _collision(self, allow_target: float | None) -> str | None:
        """Name of what the robot penetrates at its current q (target allowed that deep)."""
        hits = self.robot.contacts(self.others, 0.0)
        hits = [h for h in hits if h[2] < -OBSTACLE_PENETRATION]
        if allow_target is not None:
            hits += [h for h in self.robot.contacts([self.target], 0.0) if h[2] < -allow_target]
        if not hits:
            return None
        names = self.world.body_names()
        return ", ".join(sorted({names.get(h[0], str(h[0])) for h in hits}))

    def _is_free(self, q: np.ndarray) -> bool:
        self.robot.set_arm(q)
        return self._collision(allow_target=0.0) is None

    def kinematics(self, T_world_grasp: np.ndarray) -> str | None:
        home = self.robot.home
        T_pre = translate(T_world_grasp, (0, 0, -PREGRASP)) @ T_GRASP_PANDA_HAND
        seeds = [home] + [self.rng.uniform(self.robot.lower, self.robot.upper) for _ in range(3)]
        self.q_pre = self.robot.ik(T_pre, seeds)
        if self.q_pre is None:
            return "no IK solution for the pre-grasp"
        self.approach = []
        for s in np.linspace(0, 1, APPROACH_STEPS + 1)[1:]:
            T = translate(T_world_grasp, (0, 0, -PREGRASP * (1 - s))) @ T_GRASP_PANDA_HAND
            seed = self.approach[-1] if self.approach else self.q_pre
            q = self.robot.ik(T, [seed])
            if q is None:
                return "no IK solution along the approach"
            self.approach.append(q)
        return None

    def transit(self) -> tuple[str, str] | None:
        self.robot.set_arm(self.q_pre)
        hit = self._collision(allow_target=0.0)
        if hit:
            return GRASP_FAILURE, f"collision at the pre-grasp with {hit}"
        path = planner.plan(self.robot.home, self.q_pre, self._is_free, self.robot.lower,
                            self.robot.upper, self.rng)
        if path is None:
            return ROBOT_ERROR, "no collision-free motion to the pre-grasp"
        return None

    def approach_line(self) -> str | None:
        previous = self.q_pre
        for q in self.approach:
            for s in (0.5, 1.0):
                self.robot.set_arm(previous + (q - previous) * s)
                hit = self._collision(allow_target=TARGET_PENETRATION)
                if hit:
                    return f"collision on the approach with {hit}"
            previous = q
        return None

    def close_and_lift(self, T_world_grasp: np.ndarray) -> str | None:
        q_grasp = self.approach[-1]
        T_lift = T_world_grasp.copy()
        T_lift[2, 3] += LIFT
        q_lift = self.robot.ik(T_lift @ T_GRASP_PANDA_HAND, [q_grasp])  # leaves the arm at q_grasp
        if q_lift is None:
            return "no IK solution for the lift"
        self.robot.hold_arm(q_grasp)
        self.robot.command_fingers(0.0, CLOSE_FORCE)
        self._step(CLOSE_STEPS)
        z0 = self.world.object_pose(self.target_name)[2, 3]
        for k in range(1, LIFT_STEPS + 1):
            self.robot.hold_arm(q_grasp + (q_lift - q_grasp) * (k / LIFT_STEPS))
            pb.stepSimulation(physicsClientId=self.client)
        self._step(HOLD_STEPS)
        return self._held(z0)

    def _held(self, z0: float) -> str | None:
        for link in FINGER_LINKS:
            near = pb.getClosestPoints(self.robot.body, self.target, HELD_DISTANCE, link,
                                       physicsClientId=self.client)
            if not near:
                return "dropped: the object is not between the fingers after the lift"
        rise = self.world.object_pose(self.target_name)[2, 3] - z0
        if rise < LIFT / 2:
            return f"the object rose only {rise * 100:.1f} cm during a {LIFT * 100:.0f} cm lift"
        return None

    def _step(self, n: int) -> None:
        for _ in range(n):
            pb.stepSimulation(physicsClientId=self.client)

    def timed(self, phase: str, fn: Callable, *args):
        start = time.perf_counter()
        try:
            return fn(*args)
        finally:
            self.timings[phase] = time.perf_counter() - start


def execute_grasp(world: World, T_world_grasp: np.ndarray, target: str | None = None,
                  seed: int = 0) -> TrialOutcome:
    """Run one grasp (4, 4) in the grasp frame on `target` (default: the scene's first target)."""
    start = time.perf_counter()
    trial = None
    try:
        world.reset()
        trial = _Trial(world, target or world.scene.target, seed)
        outcome = _run(trial, np.asarray(T_world_grasp, dtype=float))
    except pb.error as e:
        timings = trial.timings if trial else {}
        outcome = TrialOutcome.failed(SIM_ERROR, f"PyBullet failed: {e}", timings)
    outcome.timings["total"] = time.perf_counter() - start
    return outcome


def _run(trial: _Trial, T_world_grasp: np.ndarray) -> TrialOutcome:
    failure = trial.timed("ik", trial.kinematics, T_world_grasp)
    if failure:
        return TrialOutcome.failed(ROBOT_ERROR, failure, trial.timings)
    blocked = trial.timed("plan", trial.transit)
    if blocked:
        return TrialOutcome.failed(*blocked, trial.timings)
    failure = trial.timed("approach", trial.approach_line)
    if failure:
        return TrialOutcome.failed(GRASP_FAILURE, failure, trial.timings)
    failure = trial.timed("close_lift", trial.close_and_lift, T_world_grasp)
    if failure:
        category = ROBOT_ERROR if failure.startswith("no IK") else GRASP_FAILURE
        return TrialOutcome.failed(category, failure, trial.timings)
    return TrialOutcome(True, SUCCESS, "lifted and held", dict(trial.timings))


def execute_grasps(world: World, T_world_grasps: np.ndarray, target: str | None = None,
                   seed: int = 0) -> list[TrialOutcome]:
    """Run a batch (B, 4, 4) of grasps, each from the same reset state, seeded per index."""
    outcomes = []
    for b, T in enumerate(np.asarray(T_world_grasps, dtype=float).reshape(-1, 4, 4)):
        if not world.is_open:
            outcomes.append(TrialOutcome.failed(SIM_ERROR, "the world was closed", {}))
            continue
        outcomes.append(execute_grasp(world, T, target, seed=seed + b))
    return outcomes
