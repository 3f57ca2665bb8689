"""Fixture geometry as boxes in the world frame (a bowl fixture is a static library object).

Boxes are the exact scene geometry that both the simulator and a collision criterion can use
(`gracelang.context.SceneGeometry`), so they are computed here, free of PyBullet.
"""

from __future__ import annotations

import numpy as np

from gracelang.context import Box
from gracelang.scenes.model import FixtureSpec, Scene


def _box(T_world_fixture: np.ndarray, center, size) -> Box:
    T_fixture_box = np.eye(4)
    T_fixture_box[:3, 3] = center
    return Box(T_world_fixture @ T_fixture_box, np.asarray(size, dtype=float) / 2)


def _table(f: FixtureSpec, floor_z: float) -> list[tuple]:
    sx, sy = f.size
    t = f.thickness
    parts: list[tuple] = [((0, 0, -t / 2), (sx, sy, t))]
    leg = f.T_world_fixture[2, 3] - t - floor_z
    if leg > 1e-3:
        for ix in (-1, 1):
            for iy in (-1, 1):
                center = (ix * (sx / 2 - 0.04), iy * (sy / 2 - 0.04), -t - leg / 2)
                parts.append((center, (0.04, 0.04, leg)))
    return parts


def _shelf(f: FixtureSpec) -> list[tuple]:
    dx, wy, hz = f.size
    t = f.thickness
    parts = [
        ((dx / 2 - t / 2, 0, hz / 2), (t, wy, hz)),  # back wall on +x
        ((0, -wy / 2 + t / 2, hz / 2), (dx, t, hz)),  # side walls
        ((0, wy / 2 - t / 2, hz / 2), (dx, t, hz)),
        ((0, 0, hz - t / 2), (dx, wy, t)),  # roof
    ]
    for z_top in f.boards:
        parts.append(((0, 0, z_top - t / 2), (dx, wy - 2 * t, t)))
    return parts


def _container(f: FixtureSpec) -> list[tuple]:
    sx, sy, sz = f.size
    t = f.thickness
    return [
        ((0, 0, -t / 2), (sx + 2 * t, sy + 2 * t, t)),
        ((sx / 2 + t / 2, 0, sz / 2), (t, sy + 2 * t, sz)),
        ((-sx / 2 - t / 2, 0, sz / 2), (t, sy + 2 * t, sz)),
        ((0, sy / 2 + t / 2, sz / 2), (sx, t, sz)),
        ((0, -sy / 2 - t / 2, sz / 2), (sx, t, sz)),
    ]


def fixture_boxes(f: FixtureSpec, floor_z: float = 0.0) -> tuple[Box, ...]:
    """The boxes a fixture is made of, in the world frame (none for a bowl)."""
    if f.type == "table":
        parts = _table(f, floor_z)
    elif f.type == "shelf":
        parts = _shelf(f)
    elif f.type == "container":
        parts = _container(f)
    elif f.type == "block":
        parts = [((0, 0, 0), f.size)]
    else:
        parts = []
    return tuple(_box(f.T_world_fixture, c, s) for c, s in parts)


def scene_boxes(scene: Scene) -> tuple[Box, ...]:
    """Every fixture box of a scene (bowl fixtures excluded; they are meshes)."""
    return tuple(b for f in scene.fixtures for b in fixture_boxes(f, scene.floor_z))
