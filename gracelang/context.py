"""The observed context `o` that criteria condition on, built from plain numpy arrays.

Perception fills it in simulation, but a user can build one from their own sensor data; no
criterion ever needs the simulator.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.errors import GraceError
from gracelang.robots import DEFAULT_ROBOT, Robot, resolve_robot, robot_key


class ContextError(GraceError):
    """An array handed to a Context has the wrong shape or holds NaN/inf."""


def _points(name: str, array: Any, allow_empty: bool = True) -> np.ndarray:
    points = np.asarray(array, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ContextError(f"{name} must have shape (N, 3), got {points.shape}")
    if not allow_empty and len(points) == 0:
        raise ContextError(f"{name} has no points")
    if not np.isfinite(points).all():
        bad = int((~np.isfinite(points)).any(axis=1).sum())
        raise ContextError(f"{name} has {bad} rows with NaN or inf; drop them before building")
    return points


def _transform(name: str, array: Any) -> np.ndarray:
    T = np.asarray(array, dtype=np.float64)
    if T.shape != (4, 4) or not np.isfinite(T).all():
        raise ContextError(f"{name} must be a finite 4x4 matrix, got shape {T.shape}")
    R = T[:3, :3]
    if not np.allclose(R @ R.T, np.eye(3), atol=1e-5) or np.linalg.det(R) < 0:
        raise ContextError(f"{name} is not a rigid transform (rotation part not orthonormal)")
    if not np.allclose(T[3], [0, 0, 0, 1]):
        raise ContextError(f"{name} last row must be [0, 0, 0, 1]")
    return T


@dataclass(frozen=True)
class ObjectCloud:
    """The target object's points in the world frame, with optional normals and part labels.

    `part_labels[k]` indexes `part_names` for point k (e.g. 0 = "handle", 1 = "blade").
    """

    points: np.ndarray  # (N, 3) [m]
    normals: np.ndarray | None = None  # (N, 3) unit
    part_labels: np.ndarray | None = None  # (N,) int
    part_names: tuple[str, ...] = ()
    kind: str | None = None  # object kind, e.g. "scissors"
    name: str | None = None  # where it came from, for messages, e.g. "object 'mug' of scene x"
    parts_hint: str | None = None  # how to give it part labels if it has none

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", _points("object points", self.points, False))
        n = len(self.points)
        if self.normals is not None:
            normals = _points("object normals", self.normals)
            if len(normals) != n:
                raise ContextError(f"object normals: {len(normals)} rows for {n} points")
            object.__setattr__(self, "normals", normals)
        if self.part_labels is not None:
            labels = np.asarray(self.part_labels, dtype=np.int64).reshape(-1)
            if len(labels) != n:
                raise ContextError(f"part labels: {len(labels)} for {n} points")
            if len(labels) and (labels.min() < 0 or labels.max() >= len(self.part_names)):
                raise ContextError(
                    f"part labels must index part_names ({len(self.part_names)} names)"
                )
            object.__setattr__(self, "part_labels", labels)


@dataclass(frozen=True)
class Box:
    """A box of scene geometry: pose of its centre and half extents."""

    T_world_box: np.ndarray  # (4, 4)
    half_extents: np.ndarray  # (3,) [m]

    def __post_init__(self) -> None:
        object.__setattr__(self, "T_world_box", _transform("box pose", self.T_world_box))
        half = np.asarray(self.half_extents, dtype=np.float64).reshape(-1)
        if half.shape != (3,) or not np.isfinite(half).all() or (half <= 0).any():
            raise ContextError(f"box half extents must be 3 positive numbers, got {half}")
        object.__setattr__(self, "half_extents", half)


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh of scene geometry in the world frame."""

    vertices: np.ndarray  # (V, 3) [m]
    faces: np.ndarray  # (F, 3) int

    def __post_init__(self) -> None:
        vertices = _points("mesh vertices", self.vertices, allow_empty=False)
        faces = np.asarray(self.faces)
        if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
            raise ContextError(f"mesh faces must have shape (F, 3), got {faces.shape}")
        if not np.issubdtype(faces.dtype, np.integer):
            raise ContextError(f"mesh faces must be integers, got {faces.dtype}")
        if faces.min() < 0 or faces.max() >= len(vertices):
            raise ContextError(f"mesh faces index {len(vertices)} vertices out of range")
        object.__setattr__(self, "vertices", vertices)
        object.__setattr__(self, "faces", faces.astype(np.int64))


@dataclass(frozen=True)
class SceneGeometry:
    """Exact collision geometry of the scene, when it is known (simulation, CAD)."""

    boxes: tuple[Box, ...] = ()
    meshes: tuple[Mesh, ...] = ()


@dataclass
class Context:
    """Everything a criterion may condition on.

    `cache` is scratch space owned by criteria (warm starts between calls on the same context);
    it never changes a criterion's result, only how fast it is found.
    """

    object: ObjectCloud | None = None
    environment_points: np.ndarray | None = None  # (M, 3) [m], world
    T_world_base: np.ndarray = field(default_factory=lambda: np.eye(4))
    scene: SceneGeometry = field(default_factory=SceneGeometry)
    task: str | None = None  # the user's intent, e.g. "handover"
    cache: dict[Hashable, Any] = field(default_factory=dict, repr=False, compare=False)
    # the robot the criteria model: a shipped description's name (`gracec robots`) or a
    # description file's path, read when a criterion asks for `robot_description`; a path or a
    # `Robot` given here is kept as its name or its file's path
    robot: str = DEFAULT_ROBOT

    def __post_init__(self) -> None:
        if not isinstance(self.robot, str):
            self.robot = robot_key(self.robot)
        if self.environment_points is not None:
            self.environment_points = _points("environment points", self.environment_points)
        self.T_world_base = _transform("T_world_base", self.T_world_base)
        if not isinstance(self.scene, SceneGeometry):
            raise ContextError(f"scene must be a SceneGeometry, got {type(self.scene).__name__}")

    @property
    def robot_description(self) -> Robot:
        """The checked description of `robot` (loaded once per file version); RobotError if
        there is no such robot or its description is bad."""
        return resolve_robot(self.robot)

    @classmethod
    def from_arrays(
        cls,
        object_points: Any = None,
        *,
        object_normals: Any = None,
        part_labels: Any = None,
        part_names: tuple[str, ...] = (),
        object_kind: str | None = None,
        environment_points: Any = None,
        T_world_base: Any = None,
        task: str | None = None,
        scene_boxes: Sequence[tuple[Any, Any]] = (),
        scene_meshes: Sequence[tuple[Any, Any]] = (),
        robot: str | Path | Robot = DEFAULT_ROBOT,
    ) -> Context:
        """Build a context from numpy arrays (any array-like), validating shapes and values.

        `scene_boxes` are (T_world_box (4, 4), half_extents (3,)) pairs and `scene_meshes`
        (vertices (V, 3), faces (F, 3)) pairs: exact scene geometry for `collision.coal`.
        `robot` is a shipped robot's name, a description file or a `gracelang.robots.Robot`.
        """
        obj = None
        if object_points is not None:
            obj = ObjectCloud(object_points, object_normals, part_labels, part_names, object_kind)
        scene = SceneGeometry(
            boxes=tuple(Box(T, half) for T, half in scene_boxes),
            meshes=tuple(Mesh(v, f) for v, f in scene_meshes),
        )
        return cls(
            object=obj,
            environment_points=environment_points,
            T_world_base=np.eye(4) if T_world_base is None else T_world_base,
            scene=scene,
            task=task,
            robot=robot if isinstance(robot, str) else robot_key(robot),
        )
