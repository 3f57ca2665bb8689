"""Perception: fuse several depth cameras into labelled clouds and a criteria `Context`.

The target cloud is every pixel the segmentation assigns to the target body; its part labels come
from the object's own convex pieces (nearest piece), so they are exact up to depth noise. The
environment cloud is every other body but the robot, cropped to a box around the target.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gracelang.context import Context, Mesh, ObjectCloud, SceneGeometry
from gracelang.geometry.clouds import estimate_normals, voxel_keep
from gracelang.robots import DEFAULT_ROBOT
from gracelang.scenes.fixtures import scene_boxes
from gracelang.scenes.model import CameraSpec
from gracelang.scenes.objects import make_object
from gracelang.sim.cameras import capture, default_cameras
from gracelang.sim.world import World

OBJECT_VOXEL = 0.002  # [m]
ENVIRONMENT_VOXEL = 0.005  # [m]
CROP_MARGIN = 0.25  # [m] around the target's cloud
PARTS_HINT = (
    "give it parts in the scene file: [[object.part]] tables with a name and box = [xmin, ymin, "
    "zmin, xmax, ymax, zmax] or sphere = [x, y, z, r] in the object frame, or mesh = a per-part "
    "file (docs/own-object.md); or drop the intention criterion"
)


@dataclass(frozen=True)
class Perception:
    """Fused clouds of all cameras; `context(target)` turns them into what criteria see."""

    world: World
    points_world: np.ndarray  # (P, 3) [m]
    body_ids: np.ndarray  # (P,)
    viewpoints: np.ndarray  # (P, 3) [m] position of the camera that saw each point
    cameras: tuple[CameraSpec, ...]

    def object_cloud(self, name: str, voxel: float = OBJECT_VOXEL) -> ObjectCloud:
        """The target's points with PCA normals, part labels, part names and kind."""
        ob = self.world.objects[name]
        mask = self.body_ids == ob.body
        points, views = self.points_world[mask], self.viewpoints[mask]
        if len(points) == 0:
            from gracelang.sim.world import SimError

            raise SimError(f"no camera sees object '{name}'; add or move cameras")
        keep = voxel_keep(points, voxel)
        points, views = points[keep], views[keep]
        T_object_world = np.linalg.inv(self.world.object_pose(name))
        points_object = points @ T_object_world[:3, :3].T + T_object_world[:3, 3]
        model = ob.model
        return ObjectCloud(
            points,
            estimate_normals(points, views),
            model.label_points(points_object) if model.labelled else None,
            model.part_names if model.labelled else (),
            model.kind,
            _describe(self.world, name),
            None if model.labelled else PARTS_HINT,
        )

    def environment_points(
        self, name: str, margin: float = CROP_MARGIN, voxel: float = ENVIRONMENT_VOXEL
    ) -> np.ndarray:
        """(M, 3) points of everything but the target and the robot, near the target."""
        target = self.world.objects[name].body
        robot = self.world.robot.body if self.world.robot is not None else -2
        own = self.points_world[self.body_ids == target]
        centre = own.mean(axis=0) if len(own) else self.world.object_pose(name)[:3, 3]
        lo = (own.min(axis=0) if len(own) else centre) - margin
        hi = (own.max(axis=0) if len(own) else centre) + margin
        mask = (self.body_ids != target) & (self.body_ids != robot)
        mask &= np.all((self.points_world >= lo) & (self.points_world <= hi), axis=1)
        points = self.points_world[mask]
        return points[voxel_keep(points, voxel)]

    def scene_geometry(self, name: str) -> SceneGeometry:
        """Exact geometry of the fixtures (boxes; bowls as meshes) and of every other object."""
        placed = [
            (self.world.object_pose(o), ob.model)
            for o, ob in self.world.objects.items()
            if o != name
        ]
        placed += [
            (f.T_world_fixture, make_object("bowl", radius=f.size[0], height=f.size[1]))
            for f in self.world.scene.fixtures
            if f.type == "bowl"
        ]
        meshes = tuple(
            Mesh(model.mesh.vertices @ T[:3, :3].T + T[:3, 3], np.asarray(model.mesh.faces))
            for T, model in placed
        )
        return SceneGeometry(scene_boxes(self.world.scene), meshes)

    def context(
        self,
        target: str | None = None,
        task: str | None = None,
        margin: float = CROP_MARGIN,
        robot: str = DEFAULT_ROBOT,
    ) -> Context:
        """The criteria Context for one target object (default: the scene's first target), for
        `robot` (a shipped name or a description file)."""
        name = target or self.world.scene.target
        return Context(
            object=self.object_cloud(name),
            environment_points=self.environment_points(name, margin),
            T_world_base=self.world.scene.robot.T_world_base,
            scene=self.scene_geometry(name),
            task=task,
            robot=robot,
        )


def perceive(
    world: World,
    cameras: tuple[CameraSpec, ...] | None = None,
    noise: float = 0.0,
    seed: int = 0,
    target: str | None = None,
    camera_count: int = 4,
    progress: Callable[[int, int], None] | None = None,
) -> Perception:
    """Render every camera of the world's current state and fuse the points.

    Cameras: the given ones, else the scene file's, else `camera_count` defaults round `target`
    (default: the scene's first target). `noise` [m] applies only to cameras that do not set
    their own. The arm is moved out of view while the cameras render, as a real one would.
    `progress(k, n)`, if given, is called after each of the n cameras.
    """
    world.ensure_settled()
    scene = world.scene
    if cameras is None:
        centre = world.object_pose(target or scene.target)[:3, 3]
        cameras = scene.cameras or default_cameras(scene, centre, camera_count, noise)
    rng = np.random.default_rng(seed)
    with world.robot_out_of_view():  # as a real arm moves aside before the cameras look
        images = []
        for k, camera in enumerate(cameras, start=1):
            images.append(capture(world.client, _with_noise(camera, noise), rng))
            if progress is not None:
                progress(k, len(cameras))
    points = np.concatenate([im.points_world for im in images])
    bodies = np.concatenate([im.body_ids for im in images])
    views = np.concatenate(
        [np.tile(im.camera.position, (len(im.points_world), 1)) for im in images]
    )
    return Perception(world, points, bodies, views, tuple(cameras))


def _describe(world: World, name: str) -> str:
    """Where an object comes from, for messages: "object 'mug' (mesh mug.obj, scene x.toml)"."""
    spec = world.scene.object(name)
    if spec.source is None:
        return f"object '{name}' (library kind {spec.kind}) of scene {world.scene.source}"
    what = "urdf" if spec.source.urdf else "mesh"
    return f"object '{name}' ({what} {spec.source.path}) of scene {world.scene.source}"


def _with_noise(camera: CameraSpec, noise: float) -> CameraSpec:
    if camera.noise > 0 or noise <= 0:
        return camera
    from dataclasses import replace

    return replace(camera, noise=noise)
