"""Choosing the arm's configuration for a grasp: IK restarts through the 7-DoF arm's null space.

One hand pose has a one-dimensional family of arm configurations (plus discrete branches), and
the first IK solution may put panda_link6 inside a shelf while another elbow is clear. `choices`
tries seeds (the criteria's own pre-grasp configuration when the caller passes it, home, then
random ones drawn from the trial's generator, so the same seed gives the same choice) for the
grasp and its Rz(π) twin; for each pre-grasp solution it follows the approach line and checks
the arm at the pre-grasp, along the approach and along the extraction (arm and carried object).
The first free combination wins; with none, the one that got furthest is kept so the trial's
phases report what went wrong, as they did with the first solution. A free candidate the planner
finds no way to is followed by the next one (execute.PLANS).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from gracelang.sim import extraction
from gracelang.sim.extraction import Extraction
from gracelang.sim.world import World

RANDOM_SEEDS = 12  # per grasp twin, after home: 26 IK seeds at most
APPROACH_STEPS = 10
TARGET_PENETRATION = 0.003  # [m] the open hand may graze the target this deep on approach
OBSTACLE_PENETRATION = 0.001  # [m]
FLIP = np.diag([-1.0, -1.0, 1.0, 1.0])  # Rz(π): the same grasp with the fingers swapped

# how far a candidate got, in the order it is checked
NO_PREGRASP_IK, NO_APPROACH_IK, PREGRASP_HIT, APPROACH_HIT, NO_EXTRACTION, FREE = range(6)


def translate(T: np.ndarray, offset) -> np.ndarray:
    """T · Trans(offset): move a pose along its own axes."""
    D = np.eye(4)
    D[:3, 3] = offset
    return T @ D


@dataclass
class Choice:
    """One candidate arm for a grasp and how far it got; `failure` says why it stopped."""

    T_world_grasp: np.ndarray
    stage: int = NO_PREGRASP_IK
    failure: str | None = "no IK solution for the pre-grasp"
    q_pre: np.ndarray | None = None
    approach: list[np.ndarray] = field(default_factory=list)
    extraction: Extraction | None = None
    tried: int = 0  # seeds tried until this choice (over both twins)


class ArmSearch:
    """The collision checks of a trial and the search over IK seeds that uses them."""

    def __init__(
        self,
        world: World,
        target: int,
        rng: np.random.Generator,
        mode: str,
        q_pre_hint: np.ndarray | None = None,
    ):
        assert world.robot is not None
        self.world, self.robot, self.client = world, world.robot, world.client
        self.target, self.rng, self.mode = target, rng, mode
        self.q_pre_hint = q_pre_hint
        self.others = world.obstacle_bodies(exclude=(target,))
        body = self.robot.body
        self._links = {  # robot link index -> its URDF name, for the failure messages
            j: pb.getJointInfo(body, j, physicsClientId=self.client)[12].decode()
            for j in range(pb.getNumJoints(body, physicsClientId=self.client))
        }

    # -- checks at the robot's current q --------------------------------------------------
    def collision(self, allow_target: float | None) -> str | None:
        """What the robot penetrates at its current q (the target allowed that deep), e.g.
        "shelf (panda_link5, panda_hand)": the bodies, then the robot's links that hit them;
        "itself (panda_link1, panda_hand)" where two links of a self-collision pair overlap."""
        hits = self.robot.contacts(self.others, 0.0)
        hits = [h for h in hits if h[2] < -OBSTACLE_PENETRATION]
        if allow_target is not None:
            hits += [h for h in self.robot.contacts([self.target], 0.0) if h[2] < -allow_target]
        if hits:
            links = sorted({h[1] for h in hits})
            return f"{self._names(h[0] for h in hits)} ({', '.join(self._link(k) for k in links)})"
        own = [h for h in self.robot.self_contacts(0.0) if h[2] < -OBSTACLE_PENETRATION]
        if own:
            links = sorted({k for h in own for k in h[:2]})
            return f"itself ({', '.join(self._link(k) for k in links)})"
        return None

    def _link(self, index: int) -> str:
        return self._links.get(index, self.robot.base_name)

    def is_free(self, q: np.ndarray) -> bool:
        self.robot.set_arm(q)
        return self.collision(allow_target=0.0) is None

    def carried_hit(self, offset: np.ndarray) -> str | None:
        """What the target would penetrate moved by `offset` [m, world] (as the hand carries
        it); the target is put back where it was."""
        position, orientation = pb.getBasePositionAndOrientation(
            self.target, physicsClientId=self.client
        )
        pb.resetBasePositionAndOrientation(
            self.target, np.add(position, offset), orientation, physicsClientId=self.client
        )
        try:
            hits = [
                body
                for body in self.others
                for c in pb.getClosestPoints(self.target, body, 0.0, physicsClientId=self.client)
                if c[8] < -OBSTACLE_PENETRATION
            ]
        finally:
            pb.resetBasePositionAndOrientation(
                self.target, position, orientation, physicsClientId=self.client
            )
        return self._names(hits)

    def touching(self, body: int, distance: float) -> str | None:
        """Names of the obstacles within `distance` [m] of `body` (the robot is no obstacle)."""
        near = [
            other
            for other in self.others
            if pb.getClosestPoints(body, other, distance, physicsClientId=self.client)
        ]
        return self._names(near)

    def _names(self, bodies) -> str | None:
        names = self.world.body_names()
        found = sorted({names.get(b, str(b)) for b in bodies})
        return ", ".join(found) if found else None

    # -- the search -----------------------------------------------------------------------
    def choices(self, T_world_grasp: np.ndarray) -> Iterator[Choice]:
        """The free candidates, in seed order, searched for only as far as they are asked for;
        meanwhile `best` is the candidate that got furthest."""
        self.best = Choice(T_world_grasp)
        for tried, (T, seed) in enumerate(self._seeds(T_world_grasp), start=1):
            choice = self._try(T, seed)
            choice.tried = tried
            if choice.stage > self.best.stage:
                self.best = choice
            if choice.stage == FREE:
                yield choice

    def _seeds(self, T_world_grasp: np.ndarray) -> Iterator[tuple[np.ndarray, np.ndarray]]:
        """(grasp twin, seed): the hint first if given (the pre-grasp configuration the
        criteria judged, `collision.robot`), then home for the grasp and for its twin
        (solutions near home are the natural ones, with room to lift and a short way there),
        then RANDOM_SEEDS random seeds for each, alternating; drawn only when reached."""
        twins = (T_world_grasp, T_world_grasp @ FLIP)
        robot = self.robot
        if self.q_pre_hint is not None:
            yield T_world_grasp, np.asarray(self.q_pre_hint, dtype=float)
        for T in twins:
            yield T, robot.home
        for _ in range(RANDOM_SEEDS):
            for T in twins:
                yield T, self.rng.uniform(robot.lower, robot.upper)

    def _try(self, T_world_grasp: np.ndarray, seed: np.ndarray) -> Choice:
        choice = Choice(T_world_grasp)
        pregrasp, T_grasp_hand = self.robot.pregrasp_distance, self.robot.T_grasp_hand
        T_pre = translate(T_world_grasp, (0, 0, -pregrasp)) @ T_grasp_hand
        choice.q_pre = self.robot.ik(T_pre, [seed])
        if choice.q_pre is None:
            return choice
        poses = [
            translate(T_world_grasp, (0, 0, -pregrasp * (1 - s))) @ T_grasp_hand
            for s in np.linspace(0, 1, APPROACH_STEPS + 1)[1:]
        ]
        approach = self._line(choice.q_pre, poses)
        if approach is None:
            return _at(choice, NO_APPROACH_IK, "no IK solution along the approach")
        choice.approach = approach
        if not self.is_free(choice.q_pre):
            return _at(choice, PREGRASP_HIT, "the pre-grasp collides")
        if self.approach_hit(choice.q_pre, approach):
            return _at(choice, APPROACH_HIT, "the approach collides")
        base = self.world.scene.robot.T_world_base[:3, 3]
        choice.extraction = extraction.plan(
            self.mode,
            T_world_grasp[:3, 2],
            approach[-1],
            self._reach_from(T_world_grasp),
            toward_robot=base - T_world_grasp[:3, 3],
        )
        if choice.extraction is None:
            return _at(choice, NO_EXTRACTION, "no IK solution for the lift")
        if choice.extraction.distance < extraction.DISTANCE / 2:
            return _at(
                choice,
                NO_EXTRACTION,
                f"no room to take the object away: {choice.extraction.describe()} "
                f"of {extraction.DISTANCE * 100:.0f} cm",
            )
        return _at(choice, FREE, None)

    def approach_hit(self, q_pre: np.ndarray, approach: list[np.ndarray]) -> str | None:
        """What the arm hits on the approach, checked at each waypoint and half-way to it."""
        previous = q_pre
        for q in approach:
            for s in (0.5, 1.0):
                self.robot.set_arm(previous + (q - previous) * s)
                hit = self.collision(allow_target=TARGET_PENETRATION)
                if hit:
                    return hit
            previous = q
        return None

    def _reach_from(self, T_world_grasp: np.ndarray):
        """extraction.ReachFn for this grasp: for `lift` IK alone (a fixed motion: nothing is
        checked while planning it); for `extract` IK that follows the path (Panda.track), the arm
        against the obstacles and the carried target."""
        T_world_hand = T_world_grasp @ self.robot.T_grasp_hand

        def reach(offset: np.ndarray, q_previous: np.ndarray) -> np.ndarray | None:
            T = T_world_hand.copy()
            T[:3, 3] += offset
            if self.mode == "lift":
                return self.robot.ik(T, [q_previous])
            q = self.robot.track(T, q_previous)
            if q is None:
                return None
            self.robot.set_arm(q)
            if self.collision(allow_target=None) or self.carried_hit(offset):
                return None
            return q

        return reach

    def _line(self, q_start: np.ndarray, poses: list[np.ndarray]) -> list[np.ndarray] | None:
        """IK for a sequence of nearby hand poses, each seeded by the previous solution."""
        out: list[np.ndarray] = []
        for T in poses:
            q = self.robot.ik(T, [out[-1] if out else q_start])
            if q is None:
                return None
            out.append(q)
        return out


def _at(choice: Choice, stage: int, failure: str | None) -> Choice:
    choice.stage, choice.failure = stage, failure
    return choice
