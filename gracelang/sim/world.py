"""A PyBullet world built from a Scene: one DIRECT client owned by one object.

The world is settled once after building and its state saved, so every trial starts from exactly
the same physics state (`reset`). Close it (or use it as a context manager) to free the client.
"""

from __future__ import annotations

import contextlib
import shutil
import tempfile
import weakref
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as pb

from gracelang.errors import GraceRuntimeError
from gracelang.robots import DEFAULT_ROBOT, Robot, resolve_robot, robot_key
from gracelang.scenes import Scene, SceneError, load_scene
from gracelang.scenes.fixtures import fixture_boxes
from gracelang.scenes.objects import PartedObject, make_object
from gracelang.sim import bodies
from gracelang.sim.decompose import object_model
from gracelang.sim.robot import Panda
from gracelang.sim.urdf_objects import add_urdf, urdf_pose

TIME_STEP = 1.0 / 240.0  # [s]
SETTLE_STEPS = 240  # one second of simulated time


class SimError(GraceRuntimeError):
    """PyBullet failed or was used on a closed world."""


@dataclass(frozen=True)
class ObjectBody:
    """An object in the world: its body id, its spec name and its part-labelled model."""

    name: str
    body: int
    model: PartedObject
    urdf: bool = False  # its frame is the URDF's base link, not the model's bottom centre


class World:
    """The simulated scene: fixtures, objects and (optionally) the robot, in one DIRECT client.

    `robot` is a shipped robot's name, a description file or a `Robot` (gracelang/robots):
    the shipped Panda is pybullet_data's Panda (gracelang.sim.robot) at the scene's base and
    home; any other description is its own URDFs (gracelang.sim.described) at the scene's base,
    at home in the scene's `[robot.homes]` entry for it, else its `ready` pose (a scene's
    `home` is the Panda's).
    """

    def __init__(
        self,
        scene: Scene,
        seed: int = 0,
        with_robot: bool = True,
        robot: str | Path | Robot = DEFAULT_ROBOT,
    ):
        self.scene, self.seed, self.with_robot = scene, seed, with_robot
        self.description = resolve_robot(robot)
        self.robot_name = robot_key(self.description)
        self.client = pb.connect(pb.DIRECT)
        if self.client < 0:
            raise SimError("could not start a PyBullet DIRECT client")
        self._folder = Path(tempfile.mkdtemp(prefix="gracelang_world_"))
        # the generated assets go even if the object is never closed (also at interpreter exit)
        weakref.finalize(self, shutil.rmtree, self._folder, ignore_errors=True)
        try:
            self._build()
            self.settle()
            self._snapshot = self._take_snapshot()
            self.reset()
        except pb.error as e:
            self.close()
            raise SimError(f"building scene '{scene.name}' failed: {e}") from e

    def _build(self) -> None:
        """Create every body from scratch (same order, so the same body ids every time)."""
        c = self.client
        reset_physics(c)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        self.objects: dict[str, ObjectBody] = {}
        self.fixture_bodies: list[int] = []
        self.robot: Panda | None = None
        self.floor = bodies.add_floor(c, self.scene.floor_z)
        for f in self.scene.fixtures:
            if f.type == "bowl":
                model = make_object("bowl", radius=f.size[0], height=f.size[1])
                body = bodies.add_object(
                    c, model, f.T_world_fixture, self._folder, f.name, fixed=True, color=f.color
                )
            else:
                body = bodies.add_boxes(c, fixture_boxes(f, self.scene.floor_z), f.color)
            self.fixture_bodies.append(body)
        for spec in self.scene.objects:
            if spec.source is not None and spec.source.urdf:
                body, model = add_urdf(c, spec)
                self.objects[spec.name] = ObjectBody(spec.name, body, model, urdf=True)
                continue
            model = object_model(spec)
            body = bodies.add_object(
                c,
                model,
                spec.T_world_object,
                self._folder,
                spec.name,
                fixed=spec.fixed,
                mass=spec.mass,
                friction=spec.friction,
            )
            self.objects[spec.name] = ObjectBody(spec.name, body, model)
        if self.with_robot:
            self.robot = self._robot()

    def _robot(self) -> Panda:
        T_world_base = self.scene.robot.T_world_base
        if self.robot_name == DEFAULT_ROBOT:
            return Panda(self.client, T_world_base, self.scene.robot.home)
        from gracelang.sim.described import DescribedRobot

        home = self.scene.robot.home_of(self.description.name)
        if home is not None and len(home) != self.description.arm.dof:
            raise SceneError(
                str(self.scene.source),
                f"robot.homes.{self.description.name}",
                f"{self.description.arm.dof} joint values (the arm's joints)",
                list(home),
            )
        return DescribedRobot(self.client, T_world_base, self.description, self._folder, home)

    # -- state ----------------------------------------------------------------------------
    def settle(self, steps: int = SETTLE_STEPS) -> None:
        """Let objects come to rest under gravity (the robot holds its home configuration)."""
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=self.client)

    def _take_snapshot(self) -> dict[int, tuple]:
        c = self.client
        return {
            ob.body: (
                *pb.getBasePositionAndOrientation(ob.body, physicsClientId=c),
                *pb.getBaseVelocity(ob.body, physicsClientId=c),
            )
            for ob in self.objects.values()
        }

    def reset(self) -> None:
        """Return to the settled state exactly: a fresh build with the settled poses.

        PyBullet's restoreState keeps contact caches and sleep timers from the previous trial,
        which makes outcomes drift by a fraction of a millimetre; rebuilding does not.
        """
        self._check_open()
        self._build()
        self._dirty = False
        c = self.client
        for body, (position, quaternion, linear, angular) in self._snapshot.items():
            pb.resetBasePositionAndOrientation(body, position, quaternion, physicsClientId=c)
            pb.resetBaseVelocity(body, linear, angular, physicsClientId=c)
            # resting clutter starts asleep, the same way every trial (touching wakes it)
            pb.changeDynamics(
                body, -1, activationState=pb.ACTIVATION_STATE_SLEEP, physicsClientId=c
            )

    @contextlib.contextmanager
    def robot_out_of_view(self) -> Iterator[None]:
        """Move the arm far away for a while (cameras look as if it had stepped aside)."""
        if self.robot is None:
            yield
            return
        self.ensure_settled()
        c, body = self.client, self.robot.body
        position, quaternion = pb.getBasePositionAndOrientation(body, physicsClientId=c)
        pb.resetBasePositionAndOrientation(body, [0, 0, -50], quaternion, physicsClientId=c)
        try:
            yield
        finally:
            pb.resetBasePositionAndOrientation(body, position, quaternion, physicsClientId=c)

    def mark_dirty(self) -> None:
        """Note that a trial moved things; the next query of the world resets it first."""
        self._dirty = True

    def ensure_settled(self) -> None:
        """Reset if a trial left the world changed (cheap when it did not)."""
        if self._dirty:
            self.reset()

    @property
    def is_open(self) -> bool:
        """False once closed; a client that died is restarted by the next reset."""
        return self.client >= 0

    def _check_open(self) -> None:
        """Raise if closed by the user; reconnect if the PyBullet client died underneath us."""
        if self.client < 0:
            raise SimError(f"the world of scene '{self.scene.name}' is closed")
        if not pb.isConnected(physicsClientId=self.client):
            self.client = pb.connect(pb.DIRECT)  # reset() rebuilds everything in it
            if self.client < 0:
                raise SimError("the PyBullet client died and could not be restarted")

    # -- queries --------------------------------------------------------------------------
    def object_pose(self, name: str) -> np.ndarray:
        """(4, 4) current pose of object `name` in the world frame."""
        self.ensure_settled()
        ob = self.objects[name]
        if ob.urdf:
            return urdf_pose(self.client, ob.body)
        return bodies.object_pose(self.client, ob.body, ob.model)

    def object_poses(self) -> dict[str, np.ndarray]:
        """Current poses of every object."""
        return {name: self.object_pose(name) for name in self.objects}

    def body_names(self) -> dict[int, str]:
        """Body id to a readable name (objects, fixtures, floor, robot)."""
        names = {ob.body: ob.name for ob in self.objects.values()}
        names.update(
            {b: f.name for b, f in zip(self.fixture_bodies, self.scene.fixtures, strict=True)}
        )
        names[self.floor] = "floor"
        if self.robot is not None:
            names[self.robot.body] = "robot"
        return names

    def obstacle_bodies(self, exclude: tuple[int, ...] = ()) -> list[int]:
        """Every body but the robot (and `exclude`): what the robot must not hit."""
        all_ids = [self.floor, *self.fixture_bodies, *(o.body for o in self.objects.values())]
        return [b for b in all_ids if b not in exclude]

    # -- lifetime -------------------------------------------------------------------------
    def close(self) -> None:
        """Disconnect the client and delete the generated assets (idempotent)."""
        if self.client >= 0:
            try:
                if pb.isConnected(physicsClientId=self.client):
                    pb.disconnect(physicsClientId=self.client)
            finally:
                self.client = -1
                shutil.rmtree(self._folder, ignore_errors=True)

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:  # a forgotten world must not leak a client
        with contextlib.suppress(Exception):
            self.close()


def reset_physics(client: int) -> None:
    """Empty the client and set the solver as every world and hand lab uses it (deterministic)."""
    pb.resetSimulation(physicsClientId=client)
    pb.setPhysicsEngineParameter(
        fixedTimeStep=TIME_STEP,
        numSolverIterations=60,
        deterministicOverlappingPairs=1,
        physicsClientId=client,
    )


def build_world(
    scene: Scene | str | Path,
    seed: int = 0,
    with_robot: bool = True,
    robot: str | Path | Robot = DEFAULT_ROBOT,
) -> World:
    """Build and settle a world from a Scene, a built-in scene name or a scene file path, with
    `robot` (a shipped name, a description file or a `Robot`; default the Panda)."""
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    return World(scene, seed, with_robot, robot)
