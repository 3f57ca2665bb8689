"""The DLS iteration of `ik_dls` for one row at a time, compiled by numba.

The same mathematics as the torch `kinematics` and `se3.log`, written out on scalars. A row
costs a few microseconds per iteration here, where a batched torch iteration costs milliseconds
of per-operation overhead whatever its size; and the slowest rows, not the batch, set the cost of
the optimizer's IK calls (benchmarks/bench_optimize.py). Compiled on first use and cached beside
this file (`cache=True`), so only a fresh install pays the few seconds of compilation.
"""

from __future__ import annotations

import numpy as np
from numba import njit

_SMALL_ANGLE = 1e-4  # [rad] below this angle the series expansions of log are used
_NEAR_PI = -0.99  # cos θ below which the rotation axis is read from the symmetric part


@njit(cache=True)
def workspace(n):
    """Scratch arrays for `forward`: joint axes (n, 3) and origins (n, 3), one 3 × 3 product."""
    return np.empty((n, 3)), np.empty((n, 3)), np.empty((3, 3))


@njit(cache=True)
def forward(chain, q, R, t, J, work):
    """Fill R (3, 3), t (3,) with the frame pose and J (6, n) with its LOCAL Jacobian at q (n,).

    `chain` = (offsets (n, 3), rotations (n, 3, 3), axes (n,), frame offset (3,), frame
    rotation (3, 3)), as in `SerialChain`; `work` from `workspace(n)` (nothing is allocated
    here: this runs a dozen times per row).
    """
    offsets, rotations, axes, frame_offset, frame_rotation = chain
    axis_w, origin_w, tmp = work
    n = q.shape[0]
    for r in range(3):
        t[r] = 0.0
        for c in range(3):
            R[r, c] = 1.0 if r == c else 0.0
    for k in range(n):
        _through_joint(R, t, offsets[k], rotations[k], axes[k], q[k], tmp)
        for r in range(3):
            axis_w[k, r] = R[r, axes[k]]
            origin_w[k, r] = t[r]
    _add_rotated(R, frame_offset, t)
    _matmul(R, frame_rotation, tmp)
    R[:, :] = tmp
    for k in range(n):
        ax, ay, az = axis_w[k, 0], axis_w[k, 1], axis_w[k, 2]
        lx, ly, lz = t[0] - origin_w[k, 0], t[1] - origin_w[k, 1], t[2] - origin_w[k, 2]
        cx, cy, cz = ay * lz - az * ly, az * lx - ax * lz, ax * ly - ay * lx  # axis × lever
        for r in range(3):
            J[r, k] = R[0, r] * cx + R[1, r] * cy + R[2, r] * cz
            J[3 + r, k] = R[0, r] * ax + R[1, r] * ay + R[2, r] * az


@njit(cache=True)
def _through_joint(R, t, offset, rotation, a, angle, tmp):
    """(R, t) of a joint's parent frame becomes its link's frame, in place: the joint's fixed
    placement (offset (3,), rotation (3, 3)), then its rotation by `angle` about axis a."""
    _add_rotated(R, offset, t)
    _matmul(R, rotation, tmp)
    i, j = (a + 1) % 3, (a + 2) % 3
    c, s = np.cos(angle), np.sin(angle)
    for r in range(3):
        ti, tj = tmp[r, i], tmp[r, j]
        R[r, a] = tmp[r, a]
        R[r, i] = c * ti + s * tj
        R[r, j] = c * tj - s * ti


@njit(cache=True)
def link_frames(chain, q, R_links, t_links):
    """Fill R_links (B, n, 3, 3), t_links (B, n, 3) with the frames of the links after their
    joints' rotations at configurations q (B, n), as `kinematics.link_frames` (no autograd)."""
    offsets, rotations, axes = chain[0], chain[1], chain[2]
    B, n = q.shape
    R, t, tmp = np.empty((3, 3)), np.empty(3), np.empty((3, 3))
    for b in range(B):
        for r in range(3):
            t[r] = 0.0
            for c in range(3):
                R[r, c] = 1.0 if r == c else 0.0
        for k in range(n):
            _through_joint(R, t, offsets[k], rotations[k], axes[k], q[b, k], tmp)
            R_links[b, k] = R
            t_links[b, k] = t


@njit(cache=True)
def _add_rotated(R, v, t):
    """t += R v, on 3-vectors (the small products are written out: no BLAS call)."""
    for r in range(3):
        t[r] += R[r, 0] * v[0] + R[r, 1] * v[1] + R[r, 2] * v[2]


@njit(cache=True)
def _matmul(A, B, out):
    for r in range(3):
        for c in range(3):
            out[r, c] = A[r, 0] * B[0, c] + A[r, 1] * B[1, c] + A[r, 2] * B[2, c]


@njit(cache=True)
def body_error(R, t, R_target, t_target, e):
    """Fill e (6,) with log(T⁻¹ T*) = (v, ω), as `se3.log(se3.inverse(T) @ T_target)`.

    Written on scalars (no temporary arrays): it runs once per row and iteration.
    """
    E = np.empty((3, 3))  # Rᵀ R*
    for r in range(3):
        for c in range(3):
            E[r, c] = R[0, r] * R_target[0, c] + R[1, r] * R_target[1, c] + R[2, r] * R_target[2, c]
    dx, dy, dz = t_target[0] - t[0], t_target[1] - t[1], t_target[2] - t[2]
    tx = R[0, 0] * dx + R[1, 0] * dy + R[2, 0] * dz  # Rᵀ (t* - t)
    ty = R[0, 1] * dx + R[1, 1] * dy + R[2, 1] * dz
    tz = R[0, 2] * dx + R[1, 2] * dy + R[2, 2] * dz
    _so3_log(E, e)
    wx, wy, wz = e[3], e[4], e[5]
    theta2 = wx * wx + wy * wy + wz * wz
    if theta2 < 1e-6:  # θ < 1e-3, as se3.log
        d = 1.0 / 12 + theta2 / 720 + theta2 * theta2 / 30240
    else:
        theta = np.sqrt(theta2)
        a = np.sin(theta) / theta
        b = (1 - np.cos(theta)) / theta2
        d = (1 - a / (2 * b)) / theta2
    # V⁻¹ t = t - ½ w×t + d w×(w×t)
    cx, cy, cz = wy * tz - wz * ty, wz * tx - wx * tz, wx * ty - wy * tx
    ex, ey, ez = wy * cz - wz * cy, wz * cx - wx * cz, wx * cy - wy * cx
    e[0] = tx - 0.5 * cx + d * ex
    e[1] = ty - 0.5 * cy + d * ey
    e[2] = tz - 0.5 * cz + d * ez


@njit(cache=True)
def _so3_log(R, e):
    """Fill e[3:6] with the rotation vector of R (3, 3), angle in [0, π]."""
    cos = min(max((R[0, 0] + R[1, 1] + R[2, 2] - 1) / 2, -1.0), 1.0)
    vx, vy, vz = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    sin = 0.5 * np.sqrt(vx * vx + vy * vy + vz * vz)
    theta = np.arctan2(sin, cos)
    if cos < _NEAR_PI:  # the antisymmetric part vanishes: read the axis from the symmetric part
        k = 0
        best = -1.0
        for i in range(3):
            aa = (R[i, i] - cos) / (1 - cos)
            if aa > best:
                best, k = aa, i
        norm2 = 0.0
        for i in range(3):
            col = R[i, k] + R[k, i] - (2 * cos if i == k else 0.0)
            e[3 + i] = col
            norm2 += col * col
        scale = theta / max(np.sqrt(norm2), 1e-12)
        if e[3] * vx + e[4] * vy + e[5] * vz < 0:
            scale = -scale
        for i in range(3):
            e[3 + i] *= scale
        return
    factor = 0.5 + theta * theta / 12 if theta < _SMALL_ANGLE else theta / (2 * sin)
    e[3], e[4], e[5] = factor * vx, factor * vy, factor * vz


@njit(cache=True)
def _factor(J, lam2, free, L):
    """Fill L (6, 6) with the Cholesky factor of J F Jᵀ + λ² I (F = diag(free)); False if a
    pivot was lost to rounding (J singular, λ tiny), which is then kept positive: huge, not NaN.
    """
    n = J.shape[1]
    ok = True
    for r in range(6):  # Cholesky–Banachiewicz on the lower triangle
        for c in range(r + 1):
            acc = lam2 if r == c else 0.0
            for k in range(n):
                acc += J[r, k] * J[c, k] * free[k]
            for k in range(c):
                acc -= L[r, k] * L[c, k]
            if r == c:
                if acc <= 0.0:
                    ok, acc = False, 1e-300
                L[r, r] = np.sqrt(acc)
            else:
                L[r, c] = acc / L[c, c]
    return ok


@njit(cache=True)
def _solve_factored(L, e, x):
    """Fill x (6,) with (L Lᵀ)⁻¹ e."""
    for r in range(6):
        acc = e[r]
        for k in range(r):
            acc -= L[r, k] * x[k]
        x[r] = acc / L[r, r]
    for r in range(5, -1, -1):
        acc = x[r]
        for k in range(r + 1, 6):
            acc -= L[k, r] * x[k]
        x[r] = acc / L[r, r]


@njit(cache=True)
def dls_step(J, e, lam2, free, dq):
    """Fill dq (n,) with Jᵀ (J Jᵀ + λ² I)⁻¹ e over the joints where `free` (n,) is True."""
    L, x = np.empty((6, 6)), np.empty(6)
    _factor(J, lam2, free, L)
    _solve_factored(L, e, x)
    for k in range(J.shape[1]):
        acc = 0.0
        for r in range(6):
            acc += J[r, k] * x[r]
        dq[k] = acc * free[k]


@njit(cache=True)
def manipulability(J, regularisation, L):
    """ω = sqrt(det(J Jᵀ + εI)) = Π diag(L) of its Cholesky factor; 0 where that fails."""
    if not _factor(J, regularisation, np.ones(J.shape[1]), L):
        return 0.0
    omega = 1.0
    for r in range(6):
        omega *= L[r, r]
    return omega


@njit(cache=True, nogil=True)
def solve_rows(chain, lower, upper, R_target, t_target, q, settings, error, iterations):
    """Run the projected DLS iteration on each row of q (B, n) in place (see `ik_dls.solve`).

    settings = (max_iterations, tolerance, damping, max_step, adaptive, patience, progress,
    limit_margin); fills error (B, 6) and iterations (B,).
    """
    max_iterations, tolerance, damping, max_step, adaptive, patience, progress, margin = settings
    n = q.shape[1]
    R, t, J = np.empty((3, 3)), np.empty(3), np.empty((6, n))
    e, dq, free = np.empty(6), np.empty(n), np.ones(n)
    work = workspace(n)
    for b in range(q.shape[0]):
        best, stalled = np.inf, 0
        for it in range(int(max_iterations) + 1):
            forward(chain, q[b], R, t, J, work)
            body_error(R, t, R_target[b], t_target[b], e)
            norm = np.sqrt(np.sum(e * e))
            stalled = 0 if norm < (1 - progress) * best else stalled + 1
            best = min(best, norm)
            iterations[b] = it
            if norm < tolerance or stalled > patience or it == max_iterations:
                break
            # damped more far from the target (or out of reach), which keeps the iteration from
            # oscillating at the edge of the workspace; near convergence plain, Newton-fast DLS
            lam2 = damping * damping + adaptive * norm * norm
            free[:] = 1.0
            dls_step(J, e, lam2, free, dq)
            # a joint on a limit that would push past it is held, and the rest make up for it
            held = False
            for k in range(n):
                if (q[b, k] <= lower[k] + margin and dq[k] < 0) or (
                    q[b, k] >= upper[k] - margin and dq[k] > 0
                ):
                    free[k], held = 0.0, True
            if held:
                dls_step(J, e, lam2, free, dq)
            scale = min(max_step / max(np.max(np.abs(dq)), 1e-12), 1.0)
            for k in range(n):
                q[b, k] = min(max(q[b, k] + scale * dq[k], lower[k]), upper[k])
        error[b] = e


@njit(cache=True)
def _cross(a, b, out):
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]


@njit(cache=True)
def omega_gradient(work, p, regularisation, grad):
    """Fill grad (n,) with dω/dq after `forward` filled `work`; returns ω.

    With the base-aligned Jacobian J (columns [z_i × (p - o_i); z_i]) and A = J Jᵀ + εI,
    dω/dq_k = ω · Σ (A⁻¹ J) ∘ ∂J/∂q_k, and for revolute joints ∂z_i/∂q_k = z_k × z_i,
    ∂o_i/∂q_k = z_k × (o_i - o_k) (k < i, else 0), ∂p/∂q_k = z_k × (p - o_k). ω is the same in
    every frame, so this is the gradient of `manipulability` of the LOCAL Jacobian too.
    """
    axis_w, origin_w, _ = work
    n = axis_w.shape[0]
    J = np.empty((6, n))
    lever, v = np.empty(3), np.empty(3)
    for i in range(n):
        for r in range(3):
            lever[r] = p[r] - origin_w[i, r]
        _cross(axis_w[i], lever, v)
        J[:3, i], J[3:, i] = v, axis_w[i]
    L = np.empty((6, 6))
    omega = manipulability(J, regularisation, L)
    if omega == 0.0:
        grad[:] = 0.0
        return 0.0
    M = np.empty((6, n))  # A⁻¹ J
    col = np.empty(6)
    for i in range(n):
        _solve_factored(L, J[:, i].copy(), col)
        M[:, i] = col
    dz, dv, w1, w2 = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for k in range(n):
        acc = 0.0
        zk = axis_w[k]
        for r in range(3):
            w1[r] = p[r] - origin_w[k, r]
        _cross(zk, w1, w2)  # ∂p/∂q_k = z_k × (p - o_k)
        for i in range(n):
            if k < i:  # joint k moves axis i and the lever arm p - o_i rigidly: ∂v = z_k × v
                _cross(zk, axis_w[i], dz)
                _cross(zk, J[:3, i], dv)
            else:  # only p moves: ∂v = z_i × ∂p
                dz[:] = 0.0
                _cross(axis_w[i], w2, dv)
            for r in range(3):
                acc += M[r, i] * dv[r] + M[3 + r, i] * dz[r]
        grad[k] = omega * acc
    return omega


@njit(cache=True, nogil=True)
def pose_terms(chain, q, damping, regularisation, R, t, J, pinv, omega, grad_omega):
    """What the criterion needs at IK solutions q (B, n), filled in place: the frame pose R (B,
    3, 3), t (B, 3), the LOCAL Jacobian J (B, 6, n) and its damped pseudo-inverse J⁺ (B, n, 6),
    the manipulability ω (B,) and its gradient dω/dq (B, n).
    """
    B, n = q.shape
    L, x, e = np.empty((6, 6)), np.empty(6), np.empty(6)
    free = np.ones(n)
    work = workspace(n)
    for b in range(B):
        forward(chain, q[b], R[b], t[b], J[b], work)
        _factor(J[b], damping * damping, free, L)
        for i in range(6):  # column i of J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹ e_i
            e[:] = 0.0
            e[i] = 1.0
            _solve_factored(L, e, x)
            for k in range(n):
                pinv[b, k, i] = np.sum(J[b, :, k] * x)
        omega[b] = omega_gradient(work, t[b], regularisation, grad_omega[b])
