"""A picture of a sensor cloud with the grasps drawn on it, as the camera saw it (no renderer).

Points are projected orthographically along the direction from the target to the camera, the
target in its own colour, grasps as hand outlines from red (low utility) to blue (high).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from gracelang.geometry.gripper import DEFAULT, GripperModel

MAX_DRAWN = 40_000  # points


def _view_axes(target: np.ndarray, viewpoint: np.ndarray) -> np.ndarray:
    """(3, 3) rows: image right, image up, towards the viewer."""
    back = viewpoint - target
    back = back / max(np.linalg.norm(back), 1e-9)
    up = np.array([0.0, 0.0, 1.0]) if abs(back[2]) < 0.95 else np.array([0.0, 1.0, 0.0])
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    return np.stack([right, np.cross(back, right), back])


def cloud_picture(
    path: Path,
    points: np.ndarray,  # (P, 3) [m] world
    target: np.ndarray,  # (P,) bool
    T_world_grasp: np.ndarray,  # (R, 4, 4)
    utility: np.ndarray,  # (R,)
    viewpoint: np.ndarray,  # (3,) [m]
    colors: np.ndarray | None = None,  # (P, 3)
    best: int = 20,
    hand: GripperModel = DEFAULT,  # the gripper drawn at each grasp
) -> Path:
    """Write the PNG and return its path."""
    centre = points[target].mean(axis=0)
    axes = _view_axes(centre, viewpoint)
    step = max(1, len(points) // MAX_DRAWN)
    shown = np.arange(0, len(points), step)
    uv = (points[shown] - centre) @ axes.T  # (P', 3)
    order = np.argsort(uv[:, 2])  # far first
    rgb = colors[shown] if colors is not None else np.full((len(shown), 3), 0.65)
    rgb = np.where(target[shown, None], [0.95, 0.6, 0.2], rgb)
    fig, ax = plt.subplots(figsize=(8, 6), dpi=100)
    ax.scatter(uv[order, 0], uv[order, 1], s=1.5, c=rgb[order], linewidths=0)
    top = np.argsort(-utility)[:best][::-1]  # best drawn last
    segments = np.einsum("rij,skj->rski", T_world_grasp[top, :3, :3], hand.outline())
    segments = segments + T_world_grasp[top, None, None, :3, 3] - centre
    flat = segments @ axes[:2].T  # (R, S, 2, 2)
    cmap = plt.get_cmap("RdYlBu")
    u = utility[top]
    norm = plt.Normalize(u.min(), max(u.max(), u.min() + 1e-9))
    for r in range(len(top)):
        for seg in flat[r]:
            ax.plot(seg[:, 0], seg[:, 1], color="black", linewidth=3.0)
            ax.plot(seg[:, 0], seg[:, 1], color=cmap(norm(u[r])), linewidth=1.8)
    span = np.abs((points[target] - centre) @ axes[:2].T).max() + 0.15
    ax.set_xlim(-span, span)
    ax.set_ylim(-0.75 * span, 0.75 * span)
    ax.set_aspect("equal")
    ax.set_axis_off()
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, fraction=0.03, label="U")
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    return path
