"""The culling and box distances of `collision.robot` for one configuration at a time, compiled by
numba.

Per configuration: each culling ball (a ball around half a link's spheres) is placed by its
link's frame and looked up in the obstacles' `DistanceBound`; the spheres of the balls that
may come within the horizon are placed and looked up in turn; the ones still near are returned
for the exact distances. In torch these were a dozen batched operations and two KD-tree queries
per call, most of the criterion's time. Compiled on first use and cached beside this file
(`cache=True`), as `ik_kernel`.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _place(R, t, p):
    """R p + t for one point p (3,)."""
    return (
        R[0, 0] * p[0] + R[0, 1] * p[1] + R[0, 2] * p[2] + t[0],
        R[1, 0] * p[0] + R[1, 1] * p[1] + R[1, 2] * p[2] + t[1],
        R[2, 0] * p[0] + R[2, 1] * p[1] + R[2, 2] * p[2] + t[2],
    )


@njit(cache=True)
def _bound(lower, origin, cell, outside, x0, x1, x2):
    """`DistanceBound.at` for one point."""
    i = int(np.floor((x0 - origin[0]) / cell))
    j = int(np.floor((x1 - origin[1]) / cell))
    k = int(np.floor((x2 - origin[2]) / cell))
    nx, ny, nz = lower.shape
    if 0 <= i < nx and 0 <= j < ny and 0 <= k < nz:
        return lower[i, j, k]
    return outside


@njit(cache=True)
def near_spheres(R, t, spheres, lower, origin, cell, outside, horizon):
    """The spheres that may lie within `horizon` of an obstacle, over configurations whose
    link frames are R (B, n, 3, 3), t (B, n, 3): configuration (M,), sphere (M,) and centre
    (M, 3) of each. `spheres` = (link (S,), centres (S, 3) in the link frame, radii (S,),
    culling group (S,), the groups' links (G,), centres (G, 3) and radii (G,)), as in
    `ArmSpheres`; the bound: lower, origin, cell, outside (`DistanceBound`)."""
    link, centres, radii, group, group_link, group_centres, group_radii = spheres
    B = R.shape[0]
    S = radii.shape[0]
    G = group_radii.shape[0]
    rows = np.empty(B * S, np.int64)
    spheres = np.empty(B * S, np.int64)
    at = np.empty((B * S, 3))
    group_near = np.empty(G, np.bool_)
    n = 0
    for b in range(B):
        for g in range(G):
            x0, x1, x2 = _place(R[b, group_link[g]], t[b, group_link[g]], group_centres[g])
            gap = _bound(lower, origin, cell, outside, x0, x1, x2)
            group_near[g] = gap < horizon + group_radii[g]
        for s in range(S):
            if not group_near[group[s]]:
                continue
            x0, x1, x2 = _place(R[b, link[s]], t[b, link[s]], centres[s])
            if _bound(lower, origin, cell, outside, x0, x1, x2) < horizon + radii[s]:
                rows[n] = b
                spheres[n] = s
                at[n, 0] = x0
                at[n, 1] = x1
                at[n, 2] = x2
                n += 1
    return rows[:n], spheres[:n], at[:n]


@njit(cache=True)
def box_gaps(points, R_box, t_box, halves):
    """Signed distance (N,) of points (N, 3) to the nearest of K boxes (rotations (K, 3, 3),
    centres (K, 3), half extents (K, 3)), and that box's index (N,) (`box_distance`'s formula:
    negative inside)."""
    N = points.shape[0]
    K = halves.shape[0]
    gap = np.full(N, np.inf)
    which = np.full(N, -1, np.int64)
    for i in range(N):
        for j in range(K):
            outside = 0.0
            deepest = -np.inf
            for c in range(3):
                u = (
                    (points[i, 0] - t_box[j, 0]) * R_box[j, 0, c]
                    + (points[i, 1] - t_box[j, 1]) * R_box[j, 1, c]
                    + (points[i, 2] - t_box[j, 2]) * R_box[j, 2, c]
                )
                q = abs(u) - halves[j, c]
                if q > 0.0:
                    outside += q * q
                deepest = max(deepest, q)
            sd = np.sqrt(outside) + min(deepest, 0.0)
            if sd < gap[i]:
                gap[i] = sd
                which[i] = j
    return gap, which
