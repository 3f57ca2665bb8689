"""Typed scene description: what a TOML scene file says, after validation, in SI units."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation


def pose_matrix(position, rpy) -> np.ndarray:
    """(4, 4) pose from a position [m] and fixed-axis roll, pitch, yaw [rad]."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = position
    return T


def matrix_rpy(T: np.ndarray) -> tuple[float, float, float]:
    """Fixed-axis roll, pitch, yaw [rad] of a pose (inverse of `pose_matrix`)."""
    roll, pitch, yaw = Rotation.from_matrix(T[:3, :3]).as_euler("xyz")
    return float(roll), float(pitch), float(yaw)


@dataclass(frozen=True)
class FixtureSpec:
    """A static piece of furniture. `T_world_fixture` sits at the fixture's reference point.

    table: reference at the centre of the top surface; `size` = (x, y) of the top.
    shelf: reference at the centre of its footprint on the floor, open towards -x; `size` =
        (depth x, width y, height z); `boards` = heights of the board top surfaces [m].
    container: reference at the centre of the inside bottom; `size` = inner (x, y, z).
    bowl: reference at the bottom centre; `size` = (radius, height).
    block: reference at the box centre; `size` = (x, y, z).
    """

    name: str
    type: str
    T_world_fixture: np.ndarray  # (4, 4)
    size: tuple[float, ...]
    thickness: float = 0.02  # [m] boards, walls, table top
    boards: tuple[float, ...] = ()
    color: tuple[float, float, float] = (0.72, 0.6, 0.45)


@dataclass(frozen=True)
class PartRegion:
    """A named part of a mesh or URDF object: a box, a sphere or a mesh file of its own.

    box: `values` = (xmin, ymin, zmin, xmax, ymax, zmax) [m]; sphere: (x, y, z, radius) [m];
    both in the object frame after `scale`. mesh: `mesh` is the part's file (scaled like the
    object), `values` is empty.
    """

    name: str
    shape: str  # "box" | "sphere" | "mesh"
    values: tuple[float, ...] = ()
    mesh: str | None = None


@dataclass(frozen=True)
class MeshSource:
    """Where a user's object comes from: a mesh file or a URDF, its scale and its parts."""

    path: str  # absolute path of the mesh (OBJ, STL, PLY, GLB/GLTF) or URDF file
    scale: float = 1.0
    parts: tuple[PartRegion, ...] = ()
    rest: str = "body"  # part name of the surface no region covers
    urdf: bool = False

    @property
    def labelled(self) -> bool:
        """True if the object has parts (a URDF's links count as parts)."""
        return bool(self.parts) or self.urdf


@dataclass(frozen=True)
class ObjectSpec:
    """A movable object placed in the world.

    From the procedural library (`source` None; its frame at the bottom centre) or from a user's
    mesh or URDF file (`source`; its frame is the file's own, scaled by `source.scale`).
    """

    name: str
    kind: str  # library kind, or for a user's object the task table's row (default "mesh")
    T_world_object: np.ndarray  # (4, 4)
    params: dict[str, float] = field(default_factory=dict)
    fixed: bool = False  # True: static (never moves), e.g. a bowl used as a fixture
    source: MeshSource | None = None
    mass: float | None = None  # [kg] default: from the volume
    friction: float | None = None  # lateral friction; default: the library objects'


@dataclass(frozen=True)
class RobotSpec:
    """Where the robot stands and its joint configuration before each trial: `home` is the
    Panda's; another robot starts from its description's `ready` pose unless `homes` names it
    (a ready pose may reach into a scene's furniture)."""

    T_world_base: np.ndarray  # (4, 4)
    home: tuple[float, ...] = (0.0, -0.6, 0.0, -2.2, 0.0, 1.7, 0.785)  # [rad] 7 arm joints
    homes: tuple[tuple[str, tuple[float, ...]], ...] = ()  # (robot name, arm joints [rad])

    def home_of(self, robot: str) -> tuple[float, ...] | None:
        """The scene's home for the robot named `robot` (a description's `name`), if it has one."""
        return next((q for name, q in self.homes if name == robot), None)


@dataclass(frozen=True)
class CameraSpec:
    """A virtual depth camera with segmentation, looking from `position` at `look_at`."""

    position: tuple[float, float, float]
    look_at: tuple[float, float, float]
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    width: int = 320
    height: int = 240
    fov_deg: float = 55.0  # vertical field of view
    near: float = 0.05  # [m]
    far: float = 3.0  # [m]
    noise: float = 0.0  # [m] standard deviation of Gaussian depth noise


@dataclass(frozen=True)
class Scene:
    """A whole scene: fixtures, objects, the target(s), the robot and optional cameras."""

    name: str
    source: str  # path of the file it was read from, or "builtin:NAME"
    fixtures: tuple[FixtureSpec, ...]
    objects: tuple[ObjectSpec, ...]
    targets: tuple[str, ...]
    robot: RobotSpec
    cameras: tuple[CameraSpec, ...] = ()
    floor_z: float = 0.0  # [m] height of the ground plane
    description: str = ""

    def object(self, name: str) -> ObjectSpec:
        """The object called `name` (KeyError naming the known objects otherwise)."""
        for spec in self.objects:
            if spec.name == name:
                return spec
        raise KeyError(
            f"scene '{self.name}' has no object '{name}'; it has "
            + ", ".join(o.name for o in self.objects)
        )

    @property
    def target(self) -> str:
        """The first target object's name."""
        return self.targets[0]
