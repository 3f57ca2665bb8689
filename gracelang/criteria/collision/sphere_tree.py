"""A sphere tree over a point cloud: nested grid cells, each bounded by a sphere around one of
its own points, so a batch of boxes can skip whole cells whose points are all too far away.

Level l cuts space into cubes of edge ROOT_CELL / 2^l; the points are sorted so that every cell
of every level is one contiguous run. A cell's sphere is centred on its member point nearest the
centroid (its *representative*) with the radius that reaches every member. Signed distance to a
box is 1-Lipschitz, so for every member x of a cell with representative p and radius r:
sd(p) - r ≤ sd(x), and the cell holds a point (p itself) with sd exactly sd(p). Radii are grown
by MARGIN so that the float32 screens in `culling` stay conservative. Built once per cloud and
kept in `Context.cache` by `collision.boxes`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from scipy.spatial import cKDTree

ROOT_CELL = 0.08  # [m] edge of the coarsest cells, found with a KD-tree of their spheres
MIN_POINTS = 3.0  # refine while the finer cells would still hold this many points on average
MAX_LEVELS = 5
MARGIN = 1e-5  # [m] added to every radius: covers float32 rounding at coordinates of a few m


@dataclass(frozen=True)
class Level:
    """The cells of one level: representatives, radii and the range of their children."""

    spheres: torch.Tensor  # (4, N) float32 [m]: representative x, y, z and radius, by rows
    children: torch.Tensor  # (2, N) int64: first child (next level's cell, or point), count


@dataclass(frozen=True)
class SphereTree:
    """The cloud in tree order and its levels, coarse to fine; the last level's children are
    points."""

    points: torch.Tensor  # (M, 3) float64 [m], world, tree order
    points32: torch.Tensor  # (3, M) float32 [m], the same points, struct of arrays
    levels: tuple[Level, ...]
    roots: cKDTree  # over the representatives of levels[0]
    root_radius: float  # [m] largest radius of levels[0]


def build(points: np.ndarray) -> SphereTree:
    """Sort the cloud (M, 3) [m] into nested cells and bound each cell by a sphere."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    edges = _cell_edges(points)
    cells = [_cell_keys(points, edge) for edge in edges]  # nested: the edges halve
    order = np.lexsort(cells[::-1])  # by root cell, then by the next level's, ...
    points = points[order]
    starts = _run_starts([c[order] for c in cells])
    levels = []
    for depth, start in enumerate(starts):
        end = np.append(start[1:], len(points))
        if depth + 1 < len(starts):
            children = np.searchsorted(starts[depth + 1], start)
            counts = np.searchsorted(starts[depth + 1], end) - children
        else:
            children, counts = start, end - start
        levels.append(_level(points, start, end, children, counts))
    root_centers = levels[0].spheres[:3].T.double().numpy()
    return SphereTree(
        points=torch.from_numpy(points),
        points32=torch.from_numpy(np.ascontiguousarray(points.T, dtype=np.float32)),
        levels=tuple(levels),
        roots=cKDTree(root_centers),
        root_radius=float(levels[0].spheres[3].max()),
    )


def _cell_edges(points: np.ndarray) -> list[float]:
    """Edges [m] of the levels: halve while the cells stay populated (MIN_POINTS on average)."""
    edges = [ROOT_CELL]
    while len(edges) < MAX_LEVELS:
        n_cells = len(np.unique(_cell_keys(points, edges[-1] / 2)))
        if len(points) / n_cells < MIN_POINTS:
            break
        edges.append(edges[-1] / 2)
    return edges


def _cell_keys(points: np.ndarray, edge: float) -> np.ndarray:
    """One int64 key (M,) per point naming its cube of the given edge [m] (1-D keys sort fast)."""
    cell = np.floor(points / edge).astype(np.int64)
    cell -= cell.min(axis=0)
    span = cell.max(axis=0) + 1
    return cell[:, 0] + span[0] * (cell[:, 1] + span[1] * cell[:, 2])


def _run_starts(cells: list[np.ndarray]) -> list[np.ndarray]:
    """First index (N_l,) of every cell of every level in the sorted cloud."""
    new = np.zeros(len(cells[0]), dtype=bool)
    new[0] = True
    starts = []
    for c in cells:  # a new cell at level l starts a new cell at every finer level
        new[1:] |= c[1:] != c[:-1]
        starts.append(np.flatnonzero(new))
    return starts


def _level(points, start, end, children, counts) -> Level:
    """Representatives (member nearest the centroid) and radii of the cells [start, end)."""
    sizes = end - start
    cell = np.repeat(np.arange(len(start)), sizes)  # (M,) cell of each point
    centroid = np.add.reduceat(points, start, axis=0) / sizes[:, None]
    gap = np.linalg.norm(points - centroid[cell], axis=1)
    representative = np.lexsort((gap, cell))[start]  # nearest member first within each cell
    centers32 = points[representative].astype(np.float32)  # the members' own float32 coordinates
    reach = np.linalg.norm(points - points[representative][cell], axis=1)
    radii = np.maximum.reduceat(reach, start) + MARGIN
    return Level(
        spheres=torch.from_numpy(np.vstack([centers32.T, radii[None]]).astype(np.float32)),
        children=torch.from_numpy(np.vstack([children, counts]).astype(np.int64)),
    )
