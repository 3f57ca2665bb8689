"""Virtual depth cameras with segmentation, and back-projection of their pixels to the world.

PyBullet's TinyRenderer (CPU) gives a non-linear depth buffer and a body-id mask; inverting
projection · view turns every pixel into a world point. Depth noise is Gaussian along the ray.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as pb

from gracelang.scenes.model import CameraSpec, Scene


@dataclass(frozen=True)
class CameraImage:
    """One capture: world points of the hit pixels, their body ids, and the RGB image."""

    camera: CameraSpec
    points_world: np.ndarray  # (P, 3) [m]
    body_ids: np.ndarray  # (P,) int
    rgb: np.ndarray  # (H, W, 3) uint8
    view: np.ndarray  # (4, 4) OpenGL view matrix (world → eye)
    projection: np.ndarray  # (4, 4) OpenGL projection matrix


def matrices(camera: CameraSpec) -> tuple[list[float], list[float]]:
    """PyBullet's column-major view and projection lists for a camera."""
    view = pb.computeViewMatrix(camera.position, camera.look_at, camera.up)
    projection = pb.computeProjectionMatrixFOV(
        camera.fov_deg, camera.width / camera.height, camera.near, camera.far
    )
    return view, projection


@dataclass(frozen=True)
class _Render:
    """One camera's raw render: RGB (h, w, 3), the depth buffer and segmentation (h, w), and
    the view and projection matrices (4, 4)."""

    rgb: np.ndarray
    buffer: np.ndarray
    seg: np.ndarray
    view: np.ndarray
    projection: np.ndarray


def _render(client: int, camera: CameraSpec, flags: int = 0) -> _Render:
    """The one call to PyBullet's renderer that every view of a camera goes through."""
    view_list, proj_list = matrices(camera)
    w, h, rgb, buffer, seg = pb.getCameraImage(
        camera.width,
        camera.height,
        view_list,
        proj_list,
        renderer=pb.ER_TINY_RENDERER,
        flags=flags,
        physicsClientId=client,
    )
    return _Render(
        np.reshape(np.asarray(rgb, dtype=np.uint8), (h, w, 4))[:, :, :3],
        np.reshape(np.asarray(buffer), (h, w)),
        np.reshape(np.asarray(seg), (h, w)),
        np.asarray(view_list).reshape(4, 4).T,
        np.asarray(proj_list).reshape(4, 4).T,
    )


def capture(client: int, camera: CameraSpec, rng: np.random.Generator | None = None) -> CameraImage:
    """Render one camera and back-project the pixels that hit something."""
    r = _render(client, camera)
    rgb, view, projection, depth, seg = r.rgb, r.view, r.projection, r.buffer, r.seg
    h, w = depth.shape
    hit = (seg >= 0) & (depth < 1.0)
    v, u = np.nonzero(hit)
    ndc = np.stack(
        [(2 * u + 1) / w - 1, 1 - (2 * v + 1) / h, 2 * depth[hit] - 1, np.ones(len(u))], axis=1
    )  # (P, 4)
    world = ndc @ np.linalg.inv(projection @ view).T
    points = world[:, :3] / world[:, 3:4]
    if camera.noise > 0 and rng is not None:
        origin = np.asarray(camera.position)
        rays = points - origin
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        points = points + rays * rng.normal(0.0, camera.noise, size=(len(points), 1))
    return CameraImage(camera, points, seg[hit].astype(np.int64), rgb, view, projection)


def picture(client: int, camera: CameraSpec) -> CameraImage:
    """Render one camera for looking at: the RGB image and matrices, no points (the
    back-projection of every pixel and the segmentation mask cost more than the picture)."""
    r = _render(client, camera, flags=pb.ER_NO_SEGMENTATION_MASK)
    no_points = np.zeros((0, 3))
    return CameraImage(camera, no_points, np.zeros(0, dtype=np.int64), r.rgb, r.view, r.projection)


def look_from(
    target: np.ndarray,
    toward: np.ndarray,
    azimuth: float,
    elevation: float,
    distance: float,
    **kwargs,
) -> CameraSpec:
    """A camera on a sphere round `target`, azimuth measured from the horizontal `toward`."""
    heading = np.arctan2(toward[1], toward[0]) + azimuth
    offset = distance * np.array(
        [
            np.cos(elevation) * np.cos(heading),
            np.cos(elevation) * np.sin(heading),
            np.sin(elevation),
        ]
    )
    p, t = target + offset, target
    return CameraSpec(
        (float(p[0]), float(p[1]), float(p[2])), (float(t[0]), float(t[1]), float(t[2])), **kwargs
    )


def default_cameras(
    scene: Scene,
    target_position: np.ndarray,
    count: int = 4,
    noise: float = 0.0,
    distance: float = 0.7,
) -> tuple[CameraSpec, ...]:
    """`count` cameras spread on the robot's side of the target, looking at it.

    The robot side is the open side of shelves and boxes in every built-in scene, so looking from
    there sees what the robot can reach. Elevations alternate so clutter is seen from two heights.
    """
    toward = scene.robot.T_world_base[:3, 3] - target_position
    toward[2] = 0.0
    if np.linalg.norm(toward) < 1e-6:
        toward = np.array([-1.0, 0.0, 0.0])
    azimuths = np.linspace(-1.0, 1.0, count) if count > 1 else np.zeros(1)
    return tuple(
        look_from(target_position, toward, float(a), 0.45 + 0.3 * (k % 2), distance, noise=noise)
        for k, a in enumerate(azimuths)
    )


@dataclass(frozen=True)
class DepthView:
    """One camera as a real depth sensor reports it: metric depth, pinhole K, optical pose."""

    depth: np.ndarray  # (H, W) [m], 0 where nothing was hit
    segmentation: np.ndarray  # (H, W) body id, -1 for nothing
    rgb: np.ndarray  # (H, W, 3) uint8
    intrinsics: dict[str, float]  # fx, fy, cx, cy [px], width, height
    T_world_optical: np.ndarray  # (4, 4) camera frame: x right, y down, z forward


def depth_view(client: int, camera: CameraSpec) -> DepthView:
    """Render one camera and convert the OpenGL depth buffer to metres along the optical axis."""
    r = _render(client, camera)
    buffer, seg = r.buffer, r.seg.astype(np.int64)
    h, w = buffer.shape
    n, f = camera.near, camera.far
    depth = f * n / (f - (f - n) * buffer)
    depth[(seg < 0) | (buffer >= 1.0)] = 0.0
    fy = (h / 2) / np.tan(np.radians(camera.fov_deg) / 2)
    K = {"fx": fy, "fy": fy, "cx": w / 2 - 0.5, "cy": h / 2 - 0.5, "width": w, "height": h}
    # r.view: world -> OpenGL eye (y up, z backward)
    T_world_optical = np.linalg.inv(r.view) @ np.diag([1.0, -1.0, -1.0, 1.0])
    image = r.rgb
    return DepthView(depth, seg, image, K, T_world_optical)
