"""A grid that bounds from below the distance from any point to a set of obstacles (points and
boxes): culling by one array lookup where a nearest-neighbour query costs a microsecond.

Cells that hold an obstacle point or may touch a box are occupied; every other cell stores the
Euclidean distance e between its centre and the nearest occupied cell's centre (one distance
transform). A point p of a cell and an obstacle point x of an occupied cell each lie within
half a cell diagonal of their centres, so ‖p - x‖ ≥ e - cell·√3: the stored bound. Beyond the
grid (the obstacles' bounds grown by `margin`) the bound is `margin`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

MAX_CELLS = 4_000_000  # a grid larger than this (a floor-sized box) is coarsened to fit


@dataclass(frozen=True)
class DistanceBound:
    """lower[i, j, k] [m]: a lower bound of the distance from any point of cell (i, j, k),
    whose corner is origin + cell·(i, j, k), to the obstacles; `outside` beyond the grid."""

    origin: np.ndarray  # (3,) [m]
    cell: float  # [m]
    lower: np.ndarray  # (nx, ny, nz) float64 [m]
    outside: float  # [m]

    def at(self, points: np.ndarray) -> np.ndarray:
        """(N,) the bound at points (N, 3)."""
        index = np.floor((points - self.origin) / self.cell).astype(np.int64)
        inside = np.all((index >= 0) & (index < self.lower.shape), axis=1)
        out = np.full(len(points), self.outside)
        i = index[inside]
        out[inside] = self.lower[i[:, 0], i[:, 1], i[:, 2]]
        return out


def build(
    points: np.ndarray,
    T_boxes: np.ndarray,
    box_halves: np.ndarray,
    margin: float,
    cell: float,
) -> DistanceBound:
    """The bound of the obstacles points (N, 3) and boxes (K, 4, 4), (K, 3) half extents, exact
    enough up to `margin` [m] (farther points read `margin`), on cells of `cell` [m]."""
    corners = _box_corners(T_boxes, box_halves)
    every = np.concatenate((points.reshape(-1, 3), corners))
    if len(every) == 0:
        return DistanceBound(np.zeros(3), cell, np.full((1, 1, 1), margin), margin)
    low = every.min(0) - margin - cell
    span = every.max(0) + margin + cell - low
    while np.prod(np.ceil(span / cell)) > MAX_CELLS:
        cell *= 1.25
    shape = tuple(int(n) for n in np.ceil(span / cell))
    occupied = np.zeros(shape, dtype=bool)
    index = np.floor((points - low) / cell).astype(np.int64)
    occupied[index[:, 0], index[:, 1], index[:, 2]] = True
    for T, half in zip(T_boxes, box_halves, strict=True):
        _mark_box(occupied, low, cell, T, half)
    if not occupied.any():
        return DistanceBound(low, cell, np.full(shape, margin), margin)
    centre_gap = ndimage.distance_transform_edt(~occupied, sampling=cell)
    lower = np.clip(centre_gap - cell * np.sqrt(3.0), 0.0, margin)
    return DistanceBound(low, cell, lower, margin)


def _box_corners(T_boxes: np.ndarray, halves: np.ndarray) -> np.ndarray:
    """(8K, 3) the corners of K boxes."""
    if len(halves) == 0:
        return np.zeros((0, 3))
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1], indexing="ij")).reshape(3, 8).T
    local = signs[None] * halves[:, None]  # (K, 8, 3)
    return (np.einsum("kij,kcj->kci", T_boxes[:, :3, :3], local) + T_boxes[:, None, :3, 3]).reshape(
        -1, 3
    )


def _mark_box(occupied: np.ndarray, low: np.ndarray, cell: float, T: np.ndarray, half: np.ndarray):
    """Occupy every cell that may touch the box: its centre within the box grown by half a cell
    diagonal along each of the box's axes (a superset of the cells that meet the box)."""
    corners = _box_corners(T[None], half[None])
    first = np.maximum(np.floor((corners.min(0) - low) / cell).astype(int) - 1, 0)
    last = np.minimum(np.ceil((corners.max(0) - low) / cell).astype(int) + 1, occupied.shape)
    axes = [low[d] + cell * (np.arange(first[d], last[d]) + 0.5) for d in range(3)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), -1)  # (a, b, c, 3)
    local = (centres - T[:3, 3]) @ T[:3, :3]
    inside = np.all(np.abs(local) <= half + cell * np.sqrt(3.0) / 2, axis=-1)
    region = tuple(slice(a, b) for a, b in zip(first, last, strict=True))
    occupied[region] |= inside
