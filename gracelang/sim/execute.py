"""Executing a grasp with the Panda: IK, planned motion to the pre-grasp, approach, close, lift.

Transit and approach are kinematic (teleported along collision-checked paths, so nothing is pushed
on the way in); closing, lifting and holding are simulated dynamics. Each trial starts from the
world's saved state and cannot take a batch down: PyBullet errors become `sim_error` outcomes.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable

import numpy as np
import pybullet as pb

from gracelang.geometry.gripper import PREGRASP_DISTANCE, T_GRASP_PANDA_HAND
from gracelang.sim import planner
from gracelang.sim.outcome import GRASP_FAILURE, ROBOT_ERROR, SIM_ERROR, SUCCESS, TrialOutcome
from gracelang.sim.robot import FINGER_LINKS
from gracelang.sim.world import SimError, World

LIFT = 0.15  # [m]
CLOSE_FORCE = 40.0  # [N] per finger
APPROACH_STEPS = 10
CLOSE_STEPS, LIFT_STEPS, HOLD_STEPS = 60, 180, 60  # at 240 Hz
TARGET_PENETRATION = 0.003  # [m] the open hand may graze the target this deep on approach
OBSTACLE_PENETRATION = 0.001  # [m]
HELD_DISTANCE = 0.005  # [m] object within this of both fingers counts as held
LIFT_WAYPOINTS = 5
FLIP = np.diag([-1.0, -1.0, 1.0, 1.0])  # Rz(π): the same grasp with the fingers swapped


def translate(T: np.ndarray, offset) -> np.ndarray:
    """T · Trans(offset): move a pose along its own axes."""
    D = np.eye(4)
    D[:3, 3] = offset
    return T @ D


class _Trial:
    """One grasp trial's state; methods are its phases, each returning a failure or None."""

    def __init__(self, world: World, target: str, seed: int):
        if world.robot is None:
            raise SimError("execute_grasp needs a world built with the robot (with_robot=True)")
        if target not in world.objects:
            raise SimError(
                f"no object '{target}' in scene '{world.scene.name}'; it has "
                + ", ".join(world.objects)
            )
        self.world, self.robot = world, world.robot
        self.client = world.client
        self.target_name = target
        self.target = world.objects[target].body
        self.others = world.obstacle_bodies(exclude=(self.target,))
        self.rng = np.random.default_rng([world.seed, seed])  # IK restarts and the planner
        self.timings: dict[str, float] = {}
        self.q_pre = self.robot.home  # filled in by kinematics()
        self.approach: list[np.ndarray] = []
        self.lift: list[np.ndarray] = []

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
        """IK along pre-grasp → grasp → lift; the hand is symmetric, so G·Rz(π) is tried too."""
        failure: str | None = "no IK solution for the pre-grasp"
        for T_grasp in (T_world_grasp, T_world_grasp @ FLIP):
            failure = self._chain(T_grasp)
            if failure is None:
                self.T_world_grasp = T_grasp
                return None
        return failure

    def _chain(self, T_world_grasp: np.ndarray) -> str | None:
        robot = self.robot
        seeds = [robot.home] + [self.rng.uniform(robot.lower, robot.upper) for _ in range(4)]
        T_pre = translate(T_world_grasp, (0, 0, -PREGRASP_DISTANCE)) @ T_GRASP_PANDA_HAND
        q_pre = robot.ik(T_pre, seeds)
        if q_pre is None:
            return "no IK solution for the pre-grasp"
        self.q_pre = q_pre
        approach = self._line(
            q_pre,
            [
                translate(T_world_grasp, (0, 0, -PREGRASP_DISTANCE * (1 - s))) @ T_GRASP_PANDA_HAND
                for s in np.linspace(0, 1, APPROACH_STEPS + 1)[1:]
            ],
        )
        if approach is None:
            return "no IK solution along the approach"
        self.approach = approach
        lifts = []
        for s in np.linspace(0, 1, LIFT_WAYPOINTS + 1)[1:]:
            T = T_world_grasp.copy()
            T[2, 3] += LIFT * s
            lifts.append(T @ T_GRASP_PANDA_HAND)
        lift = self._line(approach[-1], lifts)
        if lift is None:
            return "no IK solution for the lift"
        self.lift = lift
        return None

    def _line(self, q_start: np.ndarray, poses: list[np.ndarray]) -> list[np.ndarray] | None:
        """IK for a sequence of nearby hand poses, each seeded by the previous solution."""
        out: list[np.ndarray] = []
        for T in poses:
            q = self.robot.ik(T, [out[-1] if out else q_start])
            if q is None:
                return None
            out.append(q)
        return out

    def transit(self) -> tuple[str, str] | None:
        self.robot.set_arm(self.q_pre)
        hit = self._collision(allow_target=0.0)
        if hit:
            return GRASP_FAILURE, f"collision at the pre-grasp with {hit}"
        path = planner.plan(
            self.robot.home, self.q_pre, self._is_free, self.robot.lower, self.robot.upper, self.rng
        )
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

    def close_and_lift(self) -> str | None:
        q_grasp = self.approach[-1]
        self.robot.hold_arm(q_grasp)
        self.robot.command_fingers(0.0, CLOSE_FORCE)
        self._step(CLOSE_STEPS)
        z0 = self.world.object_pose(self.target_name)[2, 3]
        waypoints = [q_grasp, *self.lift]
        per_leg = LIFT_STEPS // LIFT_WAYPOINTS
        for a, b in itertools.pairwise(waypoints):
            for k in range(1, per_leg + 1):
                self.robot.hold_arm(a + (b - a) * (k / per_leg))
                pb.stepSimulation(physicsClientId=self.client)
        self._step(HOLD_STEPS)
        return self._held(z0)

    def _held(self, z0: float) -> str | None:
        for link in FINGER_LINKS:
            near = pb.getClosestPoints(
                self.robot.body, self.target, HELD_DISTANCE, link, physicsClientId=self.client
            )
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


def execute_grasp(
    world: World,
    T_world_grasp: np.ndarray,
    target: str | None = None,
    seed: int = 0,
    keep_final_state: bool = False,
) -> TrialOutcome:
    """Run one grasp (4, 4) in the grasp frame on `target` (default: the scene's first target).

    The world is reset before the trial and, unless `keep_final_state`, again before anyone
    next reads it, so object poses read between trials are always the settled ones. `seed`
    drives IK restarts and the planner; the same world, grasp and seed give the same outcome.
    """
    start = time.perf_counter()
    trial = None
    try:
        world.reset()
        trial = _Trial(world, target or world.scene.target, seed)
        outcome = _run(trial, np.asarray(T_world_grasp, dtype=float))
    except pb.error as e:
        timings = trial.timings if trial else {}
        outcome = TrialOutcome.failed(SIM_ERROR, f"PyBullet failed: {e}", timings)
    if not keep_final_state:
        world.mark_dirty()  # the next query resets it, so readers never see a trial's leftovers
    outcome.timings["total"] = time.perf_counter() - start
    return outcome


def _run(trial: _Trial, T_world_grasp: np.ndarray) -> TrialOutcome:
    failure = trial.timed("ik", trial.kinematics, T_world_grasp)
    if failure:
        return TrialOutcome.failed(ROBOT_ERROR, failure, trial.timings)
    blocked = trial.timed("plan", trial.transit)
    if blocked:
        return TrialOutcome.failed(blocked[0], blocked[1], trial.timings)
    failure = trial.timed("approach", trial.approach_line)
    if failure:
        return TrialOutcome.failed(GRASP_FAILURE, failure, trial.timings)
    failure = trial.timed("close_lift", trial.close_and_lift)
    if failure:
        return TrialOutcome.failed(GRASP_FAILURE, failure, trial.timings)
    return TrialOutcome(True, SUCCESS, "lifted and held", dict(trial.timings))


def execute_grasps(
    world: World, T_world_grasps: np.ndarray, target: str | None = None, seed: int = 0
) -> list[TrialOutcome]:
    """Run a batch (B, 4, 4) of grasps, each from the same reset state, seeded per index."""
    outcomes = []
    for b, T in enumerate(np.asarray(T_world_grasps, dtype=float).reshape(-1, 4, 4)):
        if not world.is_open:
            outcomes.append(TrialOutcome.failed(SIM_ERROR, "the world was closed", {}))
            continue
        outcomes.append(execute_grasp(world, T, target, seed=seed + b))
    return outcomes
