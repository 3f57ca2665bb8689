"""The region distances of `intention.region` for one grasp at a time, compiled by numba.

For grasp (R, t) and point x the contact box (centre c, half extents h, grasp frame) gives
u = Rᵀ(x - t), q = |u - c| - h and the signed distance
s = sqrt(‖max(q, 0)‖² + ε²) - ε + min(max_j q_j, 0) (`contact.region_signed_distances`,
within ε = 1 nm).
Per group (preferred, avoided) the soft minimum d = m - τ log Σ_k exp(-(s_k - m)/τ) (m the
group's hard minimum), and over all points the hard minimum. Only the points with
s ≤ m + KEEP·τ enter the sum; every other term is below e^-KEEP of the largest one, so
|d - all points| ≤ τ·n·e^-KEEP (n points; ~1e-10 m for τ = 2 mm, n = 4000) and the gradients
agree to a relative n·e^-KEEP. Points come in cells, each bounded by a sphere around one of its
own points (the representative, s_rep, radius r): s is 1-Lipschitz in x, so a cell whose
s_rep - r lies beyond every bound it could matter to is skipped without touching its points.

The kernels fill the distances (B, 3) and, when asked, their derivatives (B, 3, 12) with
respect to the grasp's rotation (row-major, 9) and origin (3): ∂s/∂R_ij = n_j (x_i - t_i),
∂s/∂t_i = -Σ_j R_ij n_j with n = ∂s/∂u; a soft minimum weighs them by its softmax weights.
Compiled on first use and cached beside this file (`cache=True`), as `ik_kernel`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

KEEP = 25.0  # terms below e^-KEEP of a group's largest one are left out of its soft minimum
EPS = 1e-9  # [m] keeps the gradient of the outside distance finite (as the first version did)
MARGIN = 1e-9  # [m] on every cell bound: covers the rounding of the bound itself


@njit(cache=True)
def _local(R, t, x):
    """u = Rᵀ (x - t) for one point x (3,)."""
    d0, d1, d2 = x[0] - t[0], x[1] - t[1], x[2] - t[2]
    return (
        d0 * R[0, 0] + d1 * R[1, 0] + d2 * R[2, 0],
        d0 * R[0, 1] + d1 * R[1, 1] + d2 * R[2, 1],
        d0 * R[0, 2] + d1 * R[1, 2] + d2 * R[2, 2],
    )


@njit(cache=True)
def _signed(u0, u1, u2, box):
    """Signed distance [m] of a point at u (grasp frame) to the box (2, 3: centre, half)."""
    q0 = abs(u0 - box[0, 0]) - box[1, 0]
    q1 = abs(u1 - box[0, 1]) - box[1, 1]
    q2 = abs(u2 - box[0, 2]) - box[1, 2]
    o0, o1, o2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    outside = np.sqrt(o0 * o0 + o1 * o1 + o2 * o2 + EPS * EPS) - EPS
    return outside + min(max(q0, q1, q2), 0.0)


@njit(cache=True)
def _slope(v, half, top, inv):
    """∂s/∂u_j for one axis: v = u_j - c_j, `top` = max_j q_j, `inv` 1 / (outside norm + ε)."""
    q = abs(v) - half
    sign = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
    return sign * (max(q, 0.0) * inv + (1.0 if q == top and top <= 0 else 0.0))


@njit(cache=True)
def _normal(u, box):
    """n = ∂s/∂u (3 scalars) at a point u (3,), as torch's autograd of the signed distance."""
    v0, v1, v2 = u[0] - box[0, 0], u[1] - box[0, 1], u[2] - box[0, 2]
    q0, q1, q2 = abs(v0) - box[1, 0], abs(v1) - box[1, 1], abs(v2) - box[1, 2]
    o0, o1, o2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    inv = 1.0 / np.sqrt(o0 * o0 + o1 * o1 + o2 * o2 + EPS * EPS)
    top = max(q0, q1, q2)
    return (
        _slope(v0, box[1, 0], top, inv),
        _slope(v1, box[1, 1], top, inv),
        _slope(v2, box[1, 2], top, inv),
    )


@njit(cache=True, nogil=True)  # the hierarchy runs criteria on two threads
def distances(T, parts, box, tau, want_grad, out, jac):
    """Fill out (B, 3) with (soft min over group 0, over group 1, hard min over all) and, if
    want_grad, jac (B, 3, 12) (zeros on entry) with their derivatives.

    parts = (points (M, 3) in cell order, cells (C, 2) first point and count, cell_group (C,)
    0, 1 or 2 (neither group), reps (C, 4) representative and radius, present (2,) bool: the
    group has points); box (2, 3) centre and half extents. An absent group's entry of `out`
    is left as it is (the caller fills it).
    """
    points, cells, cell_group, reps, present = parts
    C, M = cells.shape[0], points.shape[0]
    s = np.empty(M)  # signed distances of the points visited for the current grasp
    local = np.empty((M, 3))  # their grasp-frame coordinates u
    bound = np.empty(C)  # lower bound of s over each cell
    upper = np.empty(3)  # per group: the smallest representative s (≥ the group's minimum)
    low = np.empty(3)  # per group: the minimum of s
    for b in range(T.shape[0]):
        R, t = T[b, :3, :3], T[b, :3, 3]
        upper[:] = np.inf
        for c in range(C):
            u = _local(R, t, reps[c, :3])
            sr = _signed(u[0], u[1], u[2], box)
            bound[c] = sr - reps[c, 3] - MARGIN
            upper[cell_group[c]] = min(upper[cell_group[c]], sr)
        upper_all = min(upper[0], upper[1], upper[2])
        low[:] = np.inf
        best = -1
        for c in range(C):
            g = cell_group[c]
            if bound[c] > upper_all and (g == 2 or bound[c] > upper[g] + KEEP * tau):
                continue
            for k in range(cells[c, 0], cells[c, 0] + cells[c, 1]):
                u = _local(R, t, points[k])
                local[k, 0], local[k, 1], local[k, 2] = u
                s[k] = _signed(u[0], u[1], u[2], box)
                low[g] = min(low[g], s[k])
                if best < 0 or s[k] < s[best]:
                    best = k
        seen = (local, s, bound)
        for g in range(2):
            if present[g]:
                limit = upper[g] + KEEP * tau  # cells beyond it were not visited for group g
                out[b, g] = _soft_min(
                    g, R, t, parts, seen, limit, low[g], box, tau, want_grad, jac[b, g]
                )
        out[b, 2] = s[best]
        if want_grad:
            n0, n1, n2 = _normal(local[best], box)
            _accumulate(points[best], 1.0, n0, n1, n2, jac[b, 2])
            _finish(R, t, jac[b, 2], 1.0)


@njit(cache=True)
def _soft_min(g, R, t, parts, seen, limit, m, box, tau, want_grad, acc):
    """m - τ log Σ exp(-(s - m)/τ) over group g's points within KEEP·τ of its minimum m, and
    (want_grad) acc (12,) = its derivative Σ w ∂s/∂(R, t) / Σ w, w the terms of the sum."""
    points, cells, cell_group = parts[0], parts[1], parts[2]
    local, s, bound = seen
    cut = m + KEEP * tau
    total = 0.0
    for c in range(cells.shape[0]):
        if cell_group[c] != g or bound[c] > limit:
            continue
        for k in range(cells[c, 0], cells[c, 0] + cells[c, 1]):
            if s[k] <= cut:
                w = np.exp((m - s[k]) / tau)
                total += w
                if want_grad:
                    n0, n1, n2 = _normal(local[k], box)
                    _accumulate(points[k], w, n0, n1, n2, acc)
    if want_grad:
        _finish(R, t, acc, 1.0 / total)
    return m - tau * np.log(total)


@njit(cache=True)
def _accumulate(x, w, n0, n1, n2, acc):
    """acc (12,) += w (x nᵀ row-major, n) at point x (3,): the sums `_finish` turns into
    derivatives."""
    n0, n1, n2 = w * n0, w * n1, w * n2
    for i in range(3):
        acc[3 * i] += x[i] * n0
        acc[3 * i + 1] += x[i] * n1
        acc[3 * i + 2] += x[i] * n2
    acc[9] += n0
    acc[10] += n1
    acc[11] += n2


@njit(cache=True)
def _finish(R, t, acc, scale):
    """acc (12,) := scale · ∂/∂(R row-major, t) from the sums of `_accumulate`:
    ∂s/∂R_ij = n_j (x_i - t_i), ∂s/∂t_i = -Σ_j R_ij n_j (n = ∂s/∂u)."""
    n0, n1, n2 = acc[9] * scale, acc[10] * scale, acc[11] * scale
    for i in range(3):
        acc[3 * i] = acc[3 * i] * scale - t[i] * n0
        acc[3 * i + 1] = acc[3 * i + 1] * scale - t[i] * n1
        acc[3 * i + 2] = acc[3 * i + 2] * scale - t[i] * n2
    for i in range(3):
        acc[9 + i] = -(R[i, 0] * n0 + R[i, 1] * n1 + R[i, 2] * n2)
