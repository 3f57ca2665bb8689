"""The antipodal sampler's per-candidate scans over the object's points, compiled by numba.

Each candidate (a ray, a pinch line, a grasp) looks at every object point, as the batched
torch version did with (m, N) products; here a candidate is one loop, and the hand check stops
at the first point inside a box (most candidates collide). The same formulas as the module
doc of `antipodal` states. Compiled on first use and cached beside this file (`cache=True`), as
`ik_kernel`.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def opposite(points, normals, p1, axis, min_width, max_width, ray_radius, cos_cone):
    """For each ray from p1 (m, 3) along axis (m, 3): the index of the nearest point along it
    (within `ray_radius` of the ray, between `min_width` and `max_width` along it, its normal
    within the cone of the axis: cos > `cos_cone`), -1 where none is."""
    m, N = p1.shape[0], points.shape[0]
    found = np.full(m, -1, np.int64)
    for i in range(m):
        best = np.inf
        start = _dot(axis[i], p1[i])
        for j in range(N):
            along = _dot(axis[i], points[j]) - start
            if along <= min_width or along >= max_width or along >= best:
                continue
            d0, d1, d2 = points[j, 0] - p1[i, 0], points[j, 1] - p1[i, 1], points[j, 2] - p1[i, 2]
            if d0 * d0 + d1 * d1 + d2 * d2 - along * along >= ray_radius * ray_radius:
                continue
            if _dot(axis[i], normals[j]) > cos_cone:
                best = along
                found[i] = j
    return found


@njit(cache=True)
def spans(points, p1, n1, x, ray_radius, half_finger, thickness):
    """The cloud along each line through p1 (m, 3) with direction x (m, 3) in the face of normal
    n1 (m, 3): the least and greatest offset along x (m,) of the points within `ray_radius` of
    the line both beside it and above/below the face, and whether a point under the span (as
    wide as a finger) lies deeper than `thickness` below the face (m,)."""
    m, N = p1.shape[0], points.shape[0]
    low, high = np.full(m, np.inf), np.full(m, -np.inf)
    deep = np.zeros(m, np.bool_)
    side = np.empty(3)
    for i in range(m):
        side[0] = n1[i, 1] * x[i, 2] - n1[i, 2] * x[i, 1]
        side[1] = n1[i, 2] * x[i, 0] - n1[i, 0] * x[i, 2]
        side[2] = n1[i, 0] * x[i, 1] - n1[i, 1] * x[i, 0]
        s_along, s_height, s_beside = _dot(x[i], p1[i]), _dot(n1[i], p1[i]), _dot(side, p1[i])
        for j in range(N):
            beside = abs(_dot(side, points[j]) - s_beside)
            if beside < ray_radius and abs(_dot(n1[i], points[j]) - s_height) < ray_radius:
                along = _dot(x[i], points[j]) - s_along
                low[i] = min(low[i], along)
                high[i] = max(high[i], along)
        for j in range(N):
            if abs(_dot(side, points[j]) - s_beside) >= half_finger:
                continue
            along = _dot(x[i], points[j]) - s_along
            if along <= low[i] - ray_radius or along >= high[i] + ray_radius:
                continue
            if _dot(n1[i], points[j]) - s_height < -thickness:
                deep[i] = True
                break
    return low, high, deep


@njit(cache=True)
def clear_of_points(R, t, points, centers, halves):
    """(K,) True where none of `points` (N, 3) lies strictly inside a box (centers, half
    extents (nb, 3) in the grasp frame) of grasp k (rotations R (K, 3, 3), origins t (K, 3))."""
    K, N, nb = R.shape[0], points.shape[0], centers.shape[0]
    clear = np.ones(K, np.bool_)
    for k in range(K):
        for j in range(N):
            d0, d1, d2 = points[j, 0] - t[k, 0], points[j, 1] - t[k, 1], points[j, 2] - t[k, 2]
            u0 = R[k, 0, 0] * d0 + R[k, 1, 0] * d1 + R[k, 2, 0] * d2
            u1 = R[k, 0, 1] * d0 + R[k, 1, 1] * d1 + R[k, 2, 1] * d2
            u2 = R[k, 0, 2] * d0 + R[k, 1, 2] * d1 + R[k, 2, 2] * d2
            inside = False
            for b in range(nb):
                if (
                    abs(u0 - centers[b, 0]) < halves[b, 0]
                    and abs(u1 - centers[b, 1]) < halves[b, 1]
                    and abs(u2 - centers[b, 2]) < halves[b, 2]
                ):
                    inside = True
                    break
            if inside:
                clear[k] = False
                break
    return clear
