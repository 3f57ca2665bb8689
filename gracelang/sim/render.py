"""Pictures of a scene with grasps drawn as Panda-hand outlines coloured by score.

The scene is rendered by PyBullet's TinyRenderer (shaded, part-coloured objects); grasps are
projected with the same camera matrices and drawn by matplotlib, red (low score) to blue (high),
as in the paper's figures.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

from gracelang.geometry.gripper import GripperModel, gripper_model
from gracelang.robots import DEFAULT_ROBOT, Robot
from gracelang.scenes import Scene
from gracelang.scenes.model import CameraSpec
from gracelang.sim.cameras import look_from, picture
from gracelang.sim.world import SimError, World, build_world

VIEW_SIZE = (1000, 750)  # pixels


def view_camera(
    world: World, target: str | None = None, elevation: float = 0.62, distance: float = 0.75
) -> CameraSpec:
    """A camera over the robot's shoulder, looking at the target from above and to the side."""
    scene = world.scene
    centre = world.object_pose(target or scene.target)[:3, 3]
    toward = scene.robot.T_world_base[:3, 3] - centre
    toward[2] = 0.0
    return look_from(
        centre,
        toward,
        azimuth=0.6,
        elevation=elevation,
        distance=distance,
        width=VIEW_SIZE[0],
        height=VIEW_SIZE[1],
        fov_deg=50.0,
    )


def _project(
    points_world: np.ndarray, view: np.ndarray, projection: np.ndarray, size: tuple[int, int]
) -> np.ndarray:
    """(..., 2) pixel coordinates (u right, v down) of world points."""
    homogeneous = np.concatenate([points_world, np.ones((*points_world.shape[:-1], 1))], -1)
    clip = homogeneous @ (projection @ view).T
    ndc = clip[..., :2] / clip[..., 3:4]
    return np.stack([(ndc[..., 0] + 1) / 2 * size[0], (1 - ndc[..., 1]) / 2 * size[1]], -1)


def render_world_png(
    world: World,
    png_path: str | Path,
    grasps: np.ndarray | None = None,
    scores: np.ndarray | None = None,
    camera: CameraSpec | None = None,
    title: str | None = None,
    score_range: tuple[float, float] | None = None,
    colors: Sequence[Any] | None = None,
    legend: Mapping[str, Any] | None = None,
    hand: GripperModel | None = None,
) -> Path:
    """Render a built world, with grasps (R, 4, 4) coloured by scores (R,), to a PNG.

    `colors` (R matplotlib colours) replaces the score colours, e.g. one per set of grasps that
    `legend` (label -> colour) names; scores then only order the drawing (best on top). The
    grasps are drawn as `hand` (by default the gripper of the world's robot).
    """
    camera = camera or view_camera(world)
    image = _capture_without_robot(world, camera)
    fig, ax = plt.subplots(figsize=(camera.width / 100, camera.height / 100), dpi=100)
    ax.imshow(image.rgb)
    ax.set_axis_off()
    if grasps is not None and len(grasps):
        grasps = np.asarray(grasps, float).reshape(-1, 4, 4)
        outline = (hand or gripper_model(world.robot_name)).outline()
        _draw_grasps(fig, ax, grasps, scores, image, outline, score_range, colors)
    if legend:
        handles = [plt.Line2D([], [], color=c, linewidth=3, label=k) for k, c in legend.items()]
        ax.legend(handles=handles, loc="lower right", fontsize=9)
    ax.set_title(title or f"{world.scene.name}: target '{world.scene.target}'", fontsize=13)
    fig.tight_layout()
    path = Path(png_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def _capture_without_robot(world: World, camera: CameraSpec):
    """Render with the arm out of sight (it would hide the scene)."""
    with world.robot_out_of_view():
        return picture(world.client, camera)


def _draw_grasps(
    fig, ax, grasps, scores, image, segments, score_range=None, fixed_colors=None
) -> None:
    """Each grasp (R, 4, 4) as the hand's `segments` (S, 2, 3, grasp frame), coloured by score."""
    world_segments = (
        np.einsum("rij,skj->rski", grasps[:, :3, :3], segments) + grasps[:, None, None, :3, 3]
    )  # (R, S, 2, 3)
    pixels = _project(
        world_segments, image.view, image.projection, (image.camera.width, image.camera.height)
    )
    cmap = plt.get_cmap("RdYlBu")
    if scores is None:
        colors = [cmap(1.0)] * len(grasps)
        norm = None
    else:
        scores = np.asarray(scores, dtype=float).reshape(-1)
        low, high = score_range or (scores.min(), max(scores.max(), scores.min() + 1e-9))
        norm = plt.Normalize(low, high)
        colors = [cmap(norm(s)) for s in scores]
    if fixed_colors is not None:
        colors, norm = list(fixed_colors), None
    order = np.argsort(scores) if scores is not None else np.arange(len(grasps))
    # best drawn last, on top: each grasp's black outline, then its colour, as two collections
    # per grasp in that order (one artist per grasp and layer, not one per segment: 20x faster)
    for r in order:
        for width, color in ((3.6, "black"), (2.2, colors[r])):
            ax.add_collection(
                LineCollection(pixels[r], colors=[color], linewidths=width, capstyle="round")
            )
    if norm is not None:
        mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        fig.colorbar(mappable, ax=ax, fraction=0.03, pad=0.01, label="score")


def load_grasps_npz(path: str | Path) -> tuple[np.ndarray, np.ndarray | None]:
    """Grasps (R, 4, 4) and scores (R,) or None from a grasps.npz (`transforms`, `utility`)."""
    with np.load(path) as data:
        key = "transforms" if "transforms" in data else "grasps"
        if key not in data:
            raise SimError(
                f"{path}: no 'transforms' array (R, 4, 4); it has " + ", ".join(data.files)
            )
        grasps = np.asarray(data[key], dtype=float).reshape(-1, 4, 4)
        for name in ("utility", "scores"):
            if name in data:
                return grasps, np.asarray(data[name], dtype=float).reshape(-1)
    return grasps, None


def render_scene_png(
    scene_or_name: Scene | World | str | Path,
    png_path: str | Path,
    grasps: np.ndarray | None = None,
    scores: np.ndarray | None = None,
    target: str | None = None,
    robot: str | Path | Robot = DEFAULT_ROBOT,
) -> Path:
    """Validate and render a scene (name, path, Scene or World) with optional grasps, drawn as
    `robot`'s gripper, to a PNG."""
    if isinstance(scene_or_name, World):
        return _render_target(scene_or_name, png_path, grasps, scores, target)
    with build_world(scene_or_name, with_robot=False, robot=robot) as world:  # the arm hides it
        return _render_target(world, png_path, grasps, scores, target)


def _render_target(
    world: World,
    png_path: str | Path,
    grasps: np.ndarray | None,
    scores: np.ndarray | None,
    target: str | None,
) -> Path:
    """The world framed on `target` (default: the scene's), named in the title."""
    title = f"{world.scene.name}: target '{target or world.scene.target}'"
    camera = view_camera(world, target)
    return render_world_png(world, png_path, grasps, scores, camera, title)
