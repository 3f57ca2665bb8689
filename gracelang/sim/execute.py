"""Executing a grasp with the world's robot: IK, planned motion to the pre-grasp, approach,
close, extract.

The arm is chosen by gracelang.sim.armsearch (IK restarts until the pre-grasp, approach and
extraction are free), the extraction by gracelang.sim.extraction, the way from home to the
pre-grasp by OMPL (gracelang.sim.motion.joint_planner). Transit and approach are
kinematic (teleported along collision-checked paths, so nothing is pushed on the way in);
closing, the extraction and holding are simulated dynamics. Each trial starts from the
world's saved state and cannot take a batch down: PyBullet errors become `sim_error` outcomes.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Iterator
from dataclasses import replace

import numpy as np
import pybullet as pb

from gracelang.sim import grip
from gracelang.sim.armsearch import FREE, NO_EXTRACTION, PREGRASP_HIT, ArmSearch, Choice
from gracelang.sim.extraction import DISTANCE, EXTRACTIONS, Extraction
from gracelang.sim.motion import joint_planner
from gracelang.sim.motion.assemble import grasp_trajectory
from gracelang.sim.motion.trajectory import Trajectory
from gracelang.sim.motion.verify import line_hit
from gracelang.sim.outcome import (
    DISTURBED,
    GRASP_FAILURE,
    PLANNED,
    ROBOT_ERROR,
    SIM_ERROR,
    SUCCESS,
    TrialOutcome,
)
from gracelang.sim.robot import rotation_angle
from gracelang.sim.world import TIME_STEP, SimError, World

CLOSE_FORCE = 40.0  # [N] per finger: the Panda hand's (the robot's own: `closing_force`)
CLOSE_STEPS, HOLD_STEPS = 60, 60  # at 240 Hz
HELD_DISTANCE = 0.005  # [m] object within this of both fingers counts as held
TOUCH_DISTANCE = 0.001  # [m] the held object closer than this to another body touches it
PLANS = 3  # free arm configurations the planner may try to reach, one after the other
FINE_RESOLUTION = 0.005  # [m] the transit's re-check: link frames move at most this between checks
MOTIONS = ("kinematic", "tracked")  # how the arm goes to the grasp
MOVED_DISTANCE = 0.01  # [m] tracked: an object displaced this far before closing is disturbed
MOVED_ANGLE = np.radians(10.0)  # [rad] or turned this far


class _Trial:
    """One grasp trial's state; methods are its phases, each returning a failure or None."""

    def __init__(
        self,
        world: World,
        target: str,
        seed: int,
        mode: str,
        q_pre_hint: np.ndarray | None,
        planner: str = joint_planner.PLANNERS[0],
        motion: str = MOTIONS[0],
    ):
        if world.robot is None:
            raise SimError("execute_grasp needs a world built with the robot (with_robot=True)")
        if target not in world.objects:
            raise SimError(
                f"no object '{target}' in scene '{world.scene.name}'; it has "
                + ", ".join(world.objects)
            )
        if mode not in EXTRACTIONS:
            raise SimError(f"extraction must be one of {', '.join(EXTRACTIONS)}, not '{mode}'")
        if motion not in MOTIONS:
            raise SimError(f"motion must be one of {', '.join(MOTIONS)}, not '{motion}'")
        if planner not in joint_planner.PLANNERS:
            names = ", ".join(joint_planner.PLANNERS)
            raise SimError(f"planner must be one of {names}, not '{planner}'")
        self.world, self.robot = world, world.robot
        self.client = world.client
        self.target_name = target
        self.target = world.objects[target].body
        self.rng = np.random.default_rng([world.seed, seed])  # IK restarts and the planner
        self.search = ArmSearch(world, self.target, self.rng, mode, q_pre_hint)
        self.mode, self.planner, self.motion = mode, planner, motion
        self.path: list[np.ndarray] = []  # home -> pre-grasp, once transit() found it
        self.trajectory: Trajectory | None = None  # the timed motion, once timing() made it
        self.timings: dict[str, float] = {}
        self.choice: Choice  # filled in by kinematics(), with the free ones still to try
        self.free: Iterator[Choice] = iter(())
        self.moved = 0.0  # [m] how far the object went during the extraction
        self.grip: grip.Grip | None = None  # the object in the hand, once the hand closed

    def kinematics(self, T_world_grasp: np.ndarray) -> str | None:
        """Choose the arm (armsearch): None, or the IK failure of the best candidate."""
        self.free = self.search.choices(T_world_grasp)
        self.choice = next(self.free, None) or self.search.best
        if self.choice.stage < PREGRASP_HIT or self.choice.stage == NO_EXTRACTION:
            return self.choice.failure
        return None

    def transit(self) -> tuple[str, str] | None:
        q_pre = self.choice.q_pre
        assert q_pre is not None
        self.robot.set_arm(q_pre)
        hit = self.search.collision(allow_target=0.0)
        if hit:
            return GRASP_FAILURE, f"collision at the pre-grasp with {hit}"
        robot = self.robot
        robot.set_arm(robot.home)
        hit = self.search.collision(allow_target=0.0)
        if hit:  # the planner cannot start there (a robot's ready pose may reach into a shelf)
            return ROBOT_ERROR, f"home collides with {hit}: no motion to the pre-grasp"
        for _ in range(PLANS):
            path = joint_planner.plan(
                robot.home,
                q_pre,
                self.search.is_free,
                robot.lower,
                robot.upper,
                seed=int(self.rng.integers(2**31)),
                planner=self.planner,
            )
            if path is not None and self._fine(path):
                self.path = path
                return None
            choice = next(self.free, None) if self.choice.stage == FREE else None
            if choice is None:
                break
            self.choice, q_pre = choice, choice.q_pre
            assert q_pre is not None
        return ROBOT_ERROR, "no collision-free motion to the pre-grasp"

    def _fine(self, path: list[np.ndarray]) -> bool:
        """The path re-checked so that no link frame moves more than FINE_RESOLUTION between
        two checked states (the planner checks every joint_planner.STEP rad, which can step
        over a thin object)."""
        return all(
            line_hit(a, b, self.search.is_free, self.robot.link_origins, FINE_RESOLUTION) is None
            for a, b in itertools.pairwise(path)
        )

    def timing(self) -> None:
        """The trial's Trajectory: the planned transit, the approach, close, extract, hold."""
        motion, q_pre = self.choice.extraction, self.choice.q_pre
        assert motion is not None and q_pre is not None
        q_grasp = self.choice.approach[-1]
        self.trajectory = grasp_trajectory(
            self.robot.limits,
            self.path,
            [q_pre, *self.choice.approach],
            self.robot.pregrasp_distance,
            [q_grasp, *motion.qs],
            motion.offsets,
            CLOSE_STEPS * TIME_STEP,
            HOLD_STEPS * TIME_STEP,
        )

    def approach_line(self) -> str | None:
        assert self.choice.q_pre is not None
        hit = self.search.approach_hit(self.choice.q_pre, self.choice.approach)
        return f"collision on the approach with {hit}" if hit else None

    def track_in(self) -> str | None:
        """Tracked motion: follow transit and approach with the joint motors, one target per
        physics step, from home; None, or what was knocked or pushed on the way."""
        assert self.trajectory is not None
        self.robot.set_arm(self.robot.home)  # the arm search left it elsewhere, at rest
        before = self.world.object_poses()
        end = self.trajectory.segment("approach").end
        for i in range(1, round(end / TIME_STEP) + 1):
            self.robot.track_arm(*self.trajectory.state(i * TIME_STEP))
            pb.stepSimulation(physicsClientId=self.client)
        return _disturbed(before, self.world.object_poses(), self.target_name)

    def close_and_extract(self) -> str | None:
        motion = self.choice.extraction
        assert motion is not None
        q_grasp = self.choice.approach[-1]
        self.robot.hold_arm(q_grasp)
        self.robot.command_fingers(0.0, self.robot.closing_force)
        self._step(CLOSE_STEPS)
        closed = self._in_hand()
        p0 = closed[1][:3, 3]
        if self.trajectory is not None and len(motion.qs):
            extract = self.trajectory.segment("extract")
            steps = round((extract.end - extract.start) / TIME_STEP)
            for i in range(1, steps + 1):  # the timed extraction, one target per physics step
                self.robot.hold_arm(self.trajectory.at(extract.start + i * TIME_STEP))
                pb.stepSimulation(physicsClientId=self.client)
        self._step(HOLD_STEPS)
        end = self._in_hand()
        lift = float(motion.offsets[-1][2]) if len(motion.offsets) else 0.0
        self.grip = grip.in_hand(*closed, *end, lift)
        moved = end[1][:3, 3] - p0
        self.moved = float(np.linalg.norm(moved))
        return self._held(motion, float(moved[2]))

    def _in_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """(T_world_grip, T_world_object), each (4, 4): what gracelang.sim.grip compares."""
        fingers = [
            pb.getLinkState(self.robot.body, link, physicsClientId=self.client)[4]
            for link in self.robot.finger_links
        ]
        T_world_tcp = self.robot.grasp_pose() @ self.robot.T_grasp_tcp
        T_world_grip = grip.grip_frame(T_world_tcp, np.array(fingers))
        return T_world_grip, self.world.object_pose(self.target_name)

    def _held(self, motion: Extraction, rise: float) -> str | None:
        """Held: both fingers within HELD_DISTANCE of the object, and it left its support:
        `lift` as always, risen at least half the lift; `extract`, touching nothing but the
        robot and moved at least half as far as the hand (from the grasp to the end)."""
        for link in self.robot.finger_links:
            near = pb.getClosestPoints(
                self.robot.body, self.target, HELD_DISTANCE, link, physicsClientId=self.client
            )
            if not near:
                return "dropped: the object is not between the fingers after the " + (
                    "lift" if self.mode == "lift" else "extraction"
                )
        if self.mode == "lift":
            if rise < DISTANCE / 2:
                lift = f"a {DISTANCE * 100:.0f} cm lift"
                return f"the object rose only {rise * 100:.1f} cm during {lift}"
            return None
        touching = self.search.touching(self.target, TOUCH_DISTANCE)
        if touching:
            return f"the object still touches {touching} after {motion.describe()}"
        if self.moved < motion.displacement / 2:
            return f"the object moved only {self.moved * 100:.1f} cm during {motion.describe()}"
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
    extraction: str = "extract",
    q_pre_hint: np.ndarray | None = None,
    planner: str = joint_planner.PLANNERS[0],
    motion: str = MOTIONS[0],
) -> TrialOutcome:
    """Run one grasp (4, 4) in the grasp frame on `target` (default: the scene's first target).

    `extraction` is how the object is taken away (gracelang.sim.extraction: `extract`, lift as
    far as the space above allows then retreat, or `lift`, 15 cm straight up). The world is
    reset before the trial and, unless `keep_final_state`, again before anyone next reads it,
    so object poses read between trials are always the settled ones. `seed` drives IK restarts
    and the planner; the same world, grasp and seed give the same outcome. `q_pre_hint` (7,)
    [rad] is tried first as the pre-grasp's IK seed: the configuration the criteria judged
    (`collision.robot`), so that the executor uses the arm they scored when it is free.
    `planner` is the OMPL planner for the way from home to the pre-grasp (`RRTConnect`, or
    another of gracelang.sim.motion.joint_planner.PLANNERS). `motion`: `kinematic` sets the arm
    along the checked transit and approach; `tracked` follows them with the joint motors at the
    physics rate, and an object moved 1 cm or turned 10° before the close is `disturbed`.
    """
    start = time.perf_counter()
    trial = None
    try:
        world.reset()
        trial = _Trial(
            world, target or world.scene.target, seed, extraction, q_pre_hint, planner, motion
        )
        outcome = _run(trial, np.asarray(T_world_grasp, dtype=float))
    except pb.error as e:
        timings = trial.timings if trial else {}
        outcome = TrialOutcome.failed(SIM_ERROR, f"PyBullet failed: {e}", timings)
    if not keep_final_state:
        world.mark_dirty()  # the next query resets it, so readers never see a trial's leftovers
    outcome.timings["total"] = time.perf_counter() - start
    return outcome


def plan_grasp(
    world: World,
    T_world_grasp: np.ndarray,
    target: str | None = None,
    seed: int = 0,
    extraction: str = "extract",
    q_pre_hint: np.ndarray | None = None,
    planner: str = joint_planner.PLANNERS[0],
) -> TrialOutcome:
    """The motion `execute_grasp` would run for the grasp, planned and timed but not run: an
    outcome whose `trajectory` is the motion (category `planned`), or the failure that leaves
    none (no IK, no path, a collision on the way in). For a real arm: the same arm search,
    planner, checks and timing as a simulated trial with the same world, grasp and seed."""
    start = time.perf_counter()
    world.reset()
    trial = _Trial(world, target or world.scene.target, seed, extraction, q_pre_hint, planner)
    outcome = _plan(trial, np.asarray(T_world_grasp, dtype=float)) or TrialOutcome(
        False, PLANNED, "planned, not executed", dict(trial.timings), trajectory=trial.trajectory
    )
    world.mark_dirty()
    outcome.timings["total"] = time.perf_counter() - start
    return outcome


def _plan(trial: _Trial, T_world_grasp: np.ndarray) -> TrialOutcome | None:
    """Arm, transit, approach and timing: the failure, or None with `trial.trajectory` made."""
    failure = trial.timed("ik", trial.kinematics, T_world_grasp)
    if failure:
        return TrialOutcome.failed(ROBOT_ERROR, failure, trial.timings)
    blocked = trial.timed("plan", trial.transit)
    if blocked:
        return TrialOutcome.failed(blocked[0], blocked[1], trial.timings)
    failure = trial.timed("approach", trial.approach_line)
    if failure:
        return TrialOutcome.failed(GRASP_FAILURE, failure, trial.timings)
    trial.timed("time", trial.timing)
    return None


def _run(trial: _Trial, T_world_grasp: np.ndarray) -> TrialOutcome:
    failed = _plan(trial, T_world_grasp)
    if failed:
        return failed
    if trial.motion == "tracked":
        disturbed = trial.timed("track", trial.track_in)
        if disturbed:
            outcome = TrialOutcome.failed(DISTURBED, disturbed, trial.timings)
            return replace(outcome, trajectory=trial.trajectory)
    failure = trial.timed("close_lift", trial.close_and_extract)
    assert trial.choice.extraction is not None
    motion = trial.choice.extraction.describe()
    moved = f"moved {trial.moved * 100:.1f} cm ({motion})"
    if failure:
        outcome = TrialOutcome.failed(GRASP_FAILURE, f"{failure}; {moved}", trial.timings)
    else:
        outcome = TrialOutcome(True, SUCCESS, f"lifted and held: {moved}", dict(trial.timings))
    return replace(
        outcome, moved=trial.moved, motion=motion, trajectory=trial.trajectory, grip=trial.grip
    )


def _disturbed(before: dict, after: dict, target: str) -> str | None:
    """What moved MOVED_DISTANCE or turned MOVED_ANGLE between the two pose maps, e.g. "pushed
    the mug 2.1 cm" or "knocked the bowl (turned 35°)"."""
    found = []
    for name, T0 in before.items():
        T1 = after[name]
        distance = float(np.linalg.norm(T1[:3, 3] - T0[:3, 3]))
        angle = rotation_angle(T1[:3, :3] @ T0[:3, :3].T)
        if distance >= MOVED_DISTANCE or angle >= MOVED_ANGLE:
            verb = "pushed the target" if name == target else "knocked"
            found.append(f"{verb} {name} ({distance * 100:.1f} cm, {np.degrees(angle):.0f}°)")
    return "on the way in: " + ", ".join(found) if found else None


def execute_grasps(
    world: World,
    T_world_grasps: np.ndarray,
    target: str | None = None,
    seed: int = 0,
    extraction: str = "extract",
) -> list[TrialOutcome]:
    """Run a batch (B, 4, 4) of grasps, each from the same reset state, seeded per index."""
    outcomes = []
    for b, T in enumerate(np.asarray(T_world_grasps, dtype=float).reshape(-1, 4, 4)):
        if not world.is_open:
            outcomes.append(TrialOutcome.failed(SIM_ERROR, "the world was closed", {}))
            continue
        outcomes.append(execute_grasp(world, T, target, seed=seed + b, extraction=extraction))
    return outcomes
