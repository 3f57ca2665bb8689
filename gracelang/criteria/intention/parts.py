"""The object's part points grouped for `region_kernel`: preferred, avoided, the rest, in cells.

Built once per (context, task row) and kept in `Context.cache` by `intention.region`, as
`collision.boxes` keeps its sphere tree: the kernel then visits the points cell by cell and
skips the cells that are too far from a grasp's contact region to matter.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CELL = 0.02  # [m] edge of the grid cells (finer cells cull more but cost more bounds)


@dataclass(frozen=True)
class PartPoints:
    """Points (M, 3) [m] sorted by group (0 preferred, 1 avoided, 2 neither) and then by cell.

    A point of a part that is both preferred and avoided appears in both groups.
    """

    points: np.ndarray  # (M, 3) float64 [m], world
    cells: np.ndarray  # (C, 2) int64: first point, count
    cell_group: np.ndarray  # (C,) int64: 0, 1 or 2
    reps: np.ndarray  # (C, 4) float64: representative point (a member) [m], radius [m]
    present: np.ndarray  # (2,) bool: the object has preferred / avoided points


def group_points(points: np.ndarray, preferred: np.ndarray, avoided: np.ndarray) -> PartPoints:
    """Sort the cloud (N, 3) [m] into groups and cells; preferred, avoided: (N,) bool masks."""
    neither = ~(preferred | avoided)
    index = [np.flatnonzero(mask) for mask in (preferred, avoided, neither)]
    group = np.concatenate([np.full(len(i), g) for g, i in enumerate(index)])
    grouped = np.ascontiguousarray(points[np.concatenate(index)], dtype=np.float64)
    key = _cell_keys(grouped) if len(grouped) else np.zeros(0, dtype=np.int64)
    order = np.lexsort((key, group))  # by group, then by cell
    grouped, group, key = grouped[order], group[order], key[order]
    new = np.ones(len(grouped), dtype=bool)
    new[1:] = (key[1:] != key[:-1]) | (group[1:] != group[:-1])
    start = np.flatnonzero(new)
    count = np.diff(np.append(start, len(grouped)))
    return PartPoints(
        points=grouped,
        cells=np.stack([start, count], 1).astype(np.int64),
        cell_group=group[start].astype(np.int64),
        reps=_representatives(grouped, start, count),
        present=np.array([len(index[0]) > 0, len(index[1]) > 0]),
    )


def _cell_keys(points: np.ndarray) -> np.ndarray:
    """One int64 key (M,) per point naming its cube of edge CELL."""
    cell = np.floor(points / CELL).astype(np.int64)
    cell -= cell.min(axis=0)
    span = cell.max(axis=0) + 1
    return cell[:, 0] + span[0] * (cell[:, 1] + span[1] * cell[:, 2])


def _representatives(points: np.ndarray, start: np.ndarray, count: np.ndarray) -> np.ndarray:
    """Per cell (C, 4): the member nearest the centroid and the radius that reaches all."""
    if len(start) == 0:
        return np.zeros((0, 4))
    cell = np.repeat(np.arange(len(start)), count)  # (M,)
    centroid = np.add.reduceat(points, start, axis=0) / count[:, None]
    gap = np.linalg.norm(points - centroid[cell], axis=1)
    rep = np.lexsort((gap, cell))[start]  # nearest member first within each cell
    reach = np.linalg.norm(points - points[rep][cell], axis=1)
    return np.column_stack([points[rep], np.maximum.reduceat(reach, start)])
