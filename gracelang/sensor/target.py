"""From a sensor's cloud or depth image to a criteria Context: frame, plane, target, environment.

The cloud is moved into the world frame (`T_world_camera`, identity by default), thinned on a
voxel grid (so two million points cost what twenty thousand do), its dominant plane found by
RANSAC and kept as environment (points and a thin box of exact geometry), and the target chosen:
a mask (image or per-point), a crop box, the cluster nearest a point, or else the largest
cluster off the plane.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from gracelang.context import Box, Context, ObjectCloud, SceneGeometry
from gracelang.geometry.clouds import clusters, estimate_normals, fit_plane, voxel_keep
from gracelang.io.clouds import SensorInputError, read_cloud, read_point_labels, read_pose
from gracelang.io.depth import depth_to_points, read_color, read_depth, read_intrinsics, read_mask
from gracelang.sampling.normals import estimate_normals as outward_normals

VOXEL = 0.002  # [m] the grid every cloud is thinned to first
ENVIRONMENT_VOXEL = 0.005  # [m]
CLUSTER_VOXEL = 0.004  # [m] clusters are found on this coarser grid
CLUSTER_RADIUS = 0.01  # [m] points closer than this are one object
CROP_MARGIN = 0.25  # [m] environment kept around the target
MIN_TARGET_POINTS = 30
PLANE_THRESHOLD = 0.006  # [m] points this close to the plane belong to it
SUPPORT_RADIUS = 0.3  # [m] points this close to the target's hint vote for its plane
MAX_TARGET_SPAN = 0.6  # [m] a bigger target is a cluster joined to the scene
PARTS_HINT = (
    "a sensor cloud has no part labels; drop the intention criterion, or build the Context in "
    "Python with Context.from_arrays(..., part_labels=..., part_names=...)"
)


@dataclass(frozen=True)
class SensorInput:
    """What the user gave: a cloud file or a depth image, the target and the frames."""

    cloud: Path | None = None
    depth: Path | None = None
    intrinsics: Path | None = None
    color: Path | None = None
    mask: Path | None = None  # depth: a mask image; cloud: an .npy of one label per point
    crop: tuple[float, ...] | None = None  # (6,) world-frame box [m]
    near: tuple[float, ...] | None = None  # (3,) world-frame point [m]
    T_world_camera: np.ndarray = field(default_factory=lambda: np.eye(4))
    T_world_base: np.ndarray = field(default_factory=lambda: np.eye(4))
    scale: float = 1.0  # 0.001 for a cloud in millimetres
    drop_nan: bool = False

    @property
    def camera_known(self) -> bool:
        """A depth image always has its camera; a cloud only if --camera-pose was given."""
        return self.depth is not None or not np.allclose(self.T_world_camera, np.eye(4))

    @property
    def source(self) -> Path:
        source = self.cloud if self.cloud is not None else self.depth
        assert source is not None, "a sensor input has a cloud or a depth image"
        return source


@dataclass(frozen=True)
class SensorScene:
    """The context and what was found on the way (for the report and the picture)."""

    context: Context
    points_world: np.ndarray  # (P, 3) [m] the thinned cloud
    target_mask: np.ndarray  # (P,) bool
    plane: np.ndarray  # (4,) [n, d] in the world frame, n towards the camera
    colors: np.ndarray | None  # (P, 3)
    selection: str  # how the target was chosen
    raw_points: int


def sensor_input(
    cloud: str | None = None,
    depth: str | None = None,
    intrinsics: str | None = None,
    color: str | None = None,
    mask: str | None = None,
    crop: str | None = None,
    near: str | None = None,
    base: str | None = None,
    camera_pose: str | None = None,
    units: str = "m",
    drop_nan: bool = False,
) -> SensorInput:
    """The SensorInput of the command-line flags (SensorInputError names a bad flag)."""
    if depth is not None and intrinsics is None:
        raise SensorInputError("--depth", "--intrinsics K.json beside it")
    for flag, value in (("--intrinsics", intrinsics), ("--color", color)):
        if value is not None and depth is None:
            raise SensorInputError(flag, "--depth (it belongs to a depth image)")
    box = _numbers(crop, 6, "--crop")
    if box is not None and any(box[i] >= box[i + 3] for i in range(3)):
        raise SensorInputError("--crop", "xmin,ymin,zmin,xmax,ymax,zmax with each min < max", crop)
    eye = np.eye(4)
    return SensorInput(
        cloud=Path(cloud) if cloud else None,
        depth=Path(depth) if depth else None,
        intrinsics=Path(intrinsics) if intrinsics else None,
        color=Path(color) if color else None,
        mask=Path(mask) if mask else None,
        crop=box,
        near=_numbers(near, 3, "--near"),
        T_world_camera=read_pose(camera_pose, "--camera-pose") if camera_pose else eye,
        T_world_base=read_pose(base, "--base") if base else eye,
        scale=0.001 if units == "mm" else 1.0,
        drop_nan=drop_nan,
    )


def _numbers(text: str | None, n: int, flag: str) -> tuple[float, ...] | None:
    if text is None:
        return None
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != n:
        raise SensorInputError(flag, f"{n} comma-separated numbers", text)
    return values


def sensor_context(given: SensorInput, task: str | None = None, seed: int = 0) -> SensorScene:
    """Read the sensor files and build the Context (raises SensorInputError for bad input)."""
    points, colors, mask, raw = _read(given)
    points = points @ given.T_world_camera[:3, :3].T + given.T_world_camera[:3, 3]
    keep = voxel_keep(points, VOXEL)
    points = points[keep]
    colors = None if colors is None else colors[keep]
    mask = None if mask is None else mask[keep]
    plane = _support_plane(given, points, mask, seed)
    on_plane = np.abs(points @ plane[:3] + plane[3]) < PLANE_THRESHOLD
    target, selection = _target(given, points, on_plane, mask)
    _check_target(given, points[target], selection)
    obj = points[target]
    if (obj @ plane[:3] + plane[3]).mean() < 0:
        plane = -plane  # the normal points up: to the side the target stands on
    cloud = ObjectCloud(
        obj,
        _normals(obj, given),
        name=f"the target of {given.source}",
        parts_hint=PARTS_HINT,
    )
    context = Context(
        object=cloud,
        environment_points=_environment(points, target),
        T_world_base=given.T_world_base,
        scene=SceneGeometry(boxes=(_plane_box(plane, obj),)),
        task=task,
    )
    return SensorScene(context, points, target, plane, colors, selection, raw)


def _support_plane(
    given: SensorInput, points: np.ndarray, mask: np.ndarray | None, seed: int
) -> np.ndarray:
    """(4,) the plane the target stands on: the dominant one near the target's hint.

    Near a hint (the --near point, the crop's centre, the mask's centroid) only the points
    within SUPPORT_RADIUS vote, so a shelf board wins over the floor; with no hint, all do.
    """
    hint = None
    if mask is not None:
        hint = points[mask].mean(axis=0)
    elif given.near is not None:
        hint = np.asarray(given.near)
    elif given.crop is not None:
        hint = (np.asarray(given.crop[:3]) + np.asarray(given.crop[3:])) / 2
    voters = np.ones(len(points), bool) if mask is None else ~mask
    if hint is not None:
        local = voters & (np.linalg.norm(points - hint, axis=1) < SUPPORT_RADIUS)
        voters = local if local.sum() >= 100 else voters
    return fit_plane(points[voters], PLANE_THRESHOLD, seed=seed)[0]


def _check_target(given: SensorInput, obj: np.ndarray, selection: str) -> None:
    if len(obj) < MIN_TARGET_POINTS:
        raise SensorInputError(
            given.source,
            f"a target of at least {MIN_TARGET_POINTS} points ({selection})",
            f"{len(obj)} points",
        )
    span = float(np.linalg.norm(obj.max(axis=0) - obj.min(axis=0)))
    if span > MAX_TARGET_SPAN:
        raise SensorInputError(
            given.source,
            f"a graspable target ({selection}) no larger than {MAX_TARGET_SPAN} m",
            f"{span:.2f} m across: it is joined to other things; give --crop or --mask",
        )


def _normals(obj: np.ndarray, given: SensorInput) -> np.ndarray:
    """Towards the camera if its pose is known, else away from the target's centre."""
    if given.camera_known:
        return estimate_normals(obj, np.broadcast_to(given.T_world_camera[:3, 3], obj.shape))
    return outward_normals(obj)


def _read(given: SensorInput) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None, int]:
    """(points in the sensor frame, colours, target mask, count read)."""
    if given.cloud is not None:
        cloud = read_cloud(given.cloud, given.scale, given.drop_nan)
        mask = read_point_labels(given.mask, len(cloud.points)) if given.mask else None
        return cloud.points, cloud.colors, mask, len(cloud.points)
    assert given.depth is not None and given.intrinsics is not None
    K = read_intrinsics(given.intrinsics)
    depth = read_depth(given.depth, K)
    points, pixels = depth_to_points(depth, K)
    mask = read_mask(given.mask, depth.shape).reshape(-1)[pixels] if given.mask else None
    if given.mask is not None and mask is not None and not mask.any():
        raise SensorInputError(given.mask, "a mask covering pixels with valid depth")
    colors = None
    if given.color is not None:
        colors = read_color(given.color, depth.shape).reshape(-1, 3)[pixels]
    return points, colors, mask, len(points)


def _target(
    given: SensorInput, points: np.ndarray, on_plane: np.ndarray, mask: np.ndarray | None
) -> tuple[np.ndarray, str]:
    if mask is not None:
        return mask, f"mask {given.mask}"
    off = ~on_plane
    if given.crop is not None:
        lo, hi = np.asarray(given.crop[:3]), np.asarray(given.crop[3:])
        inside = np.all((points >= lo) & (points <= hi), axis=1)
        return inside & off, f"crop box {_listed(given.crop)} without the plane"
    labels = np.full(len(points), -1)
    labels[off] = _cluster_labels(points[off])
    if not off.any():
        raise SensorInputError(given.source, "points off the supporting plane", "only a plane")
    if given.near is not None:
        index = np.flatnonzero(off)
        _, nearest = cKDTree(points[index]).query(np.asarray(given.near))
        label = labels[index[nearest]]
        return labels == label, f"the cluster nearest {_listed(given.near)}"
    counts = np.bincount(labels[off])
    return labels == int(np.argmax(counts)), "the largest cluster off the plane"


def _listed(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def _cluster_labels(points: np.ndarray) -> np.ndarray:
    """(N,) cluster of each point, found on a coarser grid and spread to the rest."""
    coarse = voxel_keep(points, CLUSTER_VOXEL)
    labels = clusters(points[coarse], CLUSTER_RADIUS)
    _, nearest = cKDTree(points[coarse]).query(points)
    return labels[nearest]


def _environment(points: np.ndarray, target: np.ndarray) -> np.ndarray:
    obj = points[target]
    lo, hi = obj.min(axis=0) - CROP_MARGIN, obj.max(axis=0) + CROP_MARGIN
    near = ~target & np.all((points >= lo) & (points <= hi), axis=1)
    env = points[near]
    return env[voxel_keep(env, ENVIRONMENT_VOXEL)]


def _plane_box(plane: np.ndarray, obj: np.ndarray, half=(0.5, 0.5, 0.01)) -> Box:
    """A thin box whose top face is the plane, centred under the target."""
    n = plane[:3]
    centre = obj.mean(axis=0)
    foot = centre - (centre @ n + plane[3]) * n  # projection of the centre onto the plane
    x = np.cross(n, [0.0, 1.0, 0.0] if abs(n[0]) > 0.9 else [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(n, x), n])
    T[:3, 3] = foot - half[2] * n
    return Box(T, np.asarray(half))
