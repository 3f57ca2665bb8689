"""Batched SE(3) in torch: poses as (..., 4, 4) float64 matrices, tangents as (..., 6) vectors.

A tangent δ = (v, ω) is (translation part, rotation vector) in the *body* frame, so that the
perturbed pose is g' = g · Exp(δ) (docs/architecture.md, Frames). Every function works on any
leading batch shape and is differentiable by autograd, including at δ = 0 and at the identity
(Taylor branches).
"""

from __future__ import annotations

import torch

_SMALL = 1e-3  # [rad] below this angle, use the series expansions (error ~θ⁶)


def hat(w: torch.Tensor) -> torch.Tensor:
    """Skew matrix [w]× (..., 3, 3) of vectors w (..., 3), so that hat(w) @ x = w × x."""
    z = torch.zeros_like(w[..., 0])
    wx, wy, wz = w.unbind(-1)
    return torch.stack(
        (
            torch.stack((z, -wz, wy), -1),
            torch.stack((wz, z, -wx), -1),
            torch.stack((-wy, wx, z), -1),
        ),
        -2,
    )


def _angle_terms(theta2: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """A = sin θ/θ, B = (1-cos θ)/θ², C = (θ - sin θ)/θ³, with series below _SMALL."""
    small = theta2 < _SMALL**2
    t2 = torch.where(small, torch.ones_like(theta2), theta2)
    t = t2.sqrt()
    t4 = theta2 * theta2
    a = torch.where(small, 1 - theta2 / 6 + t4 / 120, torch.sin(t) / t)
    b = torch.where(small, 0.5 - theta2 / 24 + t4 / 720, (1 - torch.cos(t)) / t2)
    c = torch.where(small, 1.0 / 6 - theta2 / 120 + t4 / 5040, (t - torch.sin(t)) / (t2 * t))
    return a, b, c


def so3_exp(w: torch.Tensor) -> torch.Tensor:
    """Rotation matrices (..., 3, 3) from rotation vectors (..., 3) [rad] (Rodrigues)."""
    a, b, _ = _angle_terms((w * w).sum(-1))
    W = hat(w)
    eye = torch.eye(3, dtype=w.dtype, device=w.device).expand(W.shape)
    return eye + a[..., None, None] * W + b[..., None, None] * (W @ W)


def so3_log(R: torch.Tensor) -> torch.Tensor:
    """Rotation vectors (..., 3) [rad] of rotation matrices (..., 3, 3), angle in [0, π].

    Near π the antisymmetric part vanishes, so the axis is read from the symmetric part instead.
    """
    tr = R[..., 0, 0] + R[..., 1, 1] + R[..., 2, 2]
    cos = ((tr - 1) / 2).clamp(-1.0, 1.0)
    vee = torch.stack(
        (R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]), -1
    )  # = 2 sin θ · axis
    sin = 0.5 * vee.norm(dim=-1)
    theta = torch.atan2(sin, cos)
    small = theta < 1e-4
    safe_sin = torch.where(small, torch.ones_like(sin), sin)
    factor = torch.where(small, 0.5 + theta**2 / 12, theta / (2 * safe_sin))
    w = factor[..., None] * vee
    near_pi = cos < -0.99
    if bool(near_pi.any()):
        w = torch.where(near_pi[..., None], _log_near_pi(R, theta, vee), w)
    return w


def _log_near_pi(R: torch.Tensor, theta: torch.Tensor, vee: torch.Tensor) -> torch.Tensor:
    """Rotation vector from the symmetric part: R + Rᵀ = 2 cos θ I + 2 (1 - cos θ) a aᵀ."""
    cos = torch.cos(theta)
    diag = torch.diagonal(R, dim1=-2, dim2=-1)  # (..., 3)
    aa = ((diag - cos[..., None]) / (1 - cos[..., None])).clamp(min=0.0)  # a_i²
    k = aa.argmax(-1, keepdim=True)
    col = torch.take_along_dim(R + R.transpose(-1, -2), k[..., None], dim=-1)[..., 0]  # (..., 3)
    col = col - torch.where(
        torch.nn.functional.one_hot(k[..., 0], 3).bool(), 2 * cos[..., None], 0.0
    )
    axis = col / col.norm(dim=-1, keepdim=True).clamp(min=1e-12)
    sign = torch.where((axis * vee).sum(-1, keepdim=True) < 0, -1.0, 1.0)
    return sign * axis * theta[..., None]


def left_jacobian_so3(w: torch.Tensor) -> torch.Tensor:
    """V(w) = I + B [w]× + C [w]×² (..., 3, 3): the translation factor of Exp on SE(3)."""
    _, b, c = _angle_terms((w * w).sum(-1))
    W = hat(w)
    eye = torch.eye(3, dtype=w.dtype, device=w.device).expand(W.shape)
    return eye + b[..., None, None] * W + c[..., None, None] * (W @ W)


def exp(xi: torch.Tensor) -> torch.Tensor:
    """Poses (..., 4, 4) from tangents xi = (v [m], ω [rad]) (..., 6)."""
    v, w = xi[..., :3], xi[..., 3:]
    R = so3_exp(w)
    t = (left_jacobian_so3(w) @ v[..., None])[..., 0]
    return from_rotation_translation(R, t)


def log(T: torch.Tensor) -> torch.Tensor:
    """Tangents (..., 6) = (v, ω) of poses (..., 4, 4), the inverse of `exp`."""
    w = so3_log(T[..., :3, :3])
    t = T[..., :3, 3]
    a, b, _ = _angle_terms((w * w).sum(-1))
    theta2 = (w * w).sum(-1)
    small = theta2 < _SMALL**2
    safe = torch.where(small, torch.ones_like(theta2), theta2)
    # V⁻¹ = I - ½[w]× + (1/θ²)(1 - A/(2B)) [w]×²
    d = torch.where(small, 1.0 / 12 + theta2 / 720 + theta2**2 / 30240, (1 - a / (2 * b)) / safe)
    W = hat(w)
    eye = torch.eye(3, dtype=T.dtype, device=T.device).expand(W.shape)
    V_inv = eye - 0.5 * W + d[..., None, None] * (W @ W)
    return torch.cat(((V_inv @ t[..., None])[..., 0], w), -1)


def from_rotation_translation(R: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """Poses (..., 4, 4) from rotations (..., 3, 3) and translations (..., 3)."""
    top = torch.cat((R, t[..., None]), -1)
    bottom = torch.zeros(*R.shape[:-2], 1, 4, dtype=R.dtype, device=R.device)
    bottom[..., 0, 3] = 1.0
    return torch.cat((top, bottom), -2)


def compose(T_a_b: torch.Tensor, T_b_c: torch.Tensor) -> torch.Tensor:
    """T_a_c = T_a_b · T_b_c, broadcasting the batch dimensions."""
    return T_a_b @ T_b_c


def inverse(T_a_b: torch.Tensor) -> torch.Tensor:
    """T_b_a for rigid T_a_b, using Rᵀ rather than a general matrix inverse."""
    Rt = T_a_b[..., :3, :3].transpose(-1, -2)
    return from_rotation_translation(Rt, -(Rt @ T_a_b[..., :3, 3:])[..., 0])


def transform_points(T_a_b: torch.Tensor, points_b: torch.Tensor) -> torch.Tensor:
    """points_a (..., N, 3) = T_a_b (..., 4, 4) applied to points_b (..., N, 3)."""
    R = T_a_b[..., :3, :3]
    return points_b @ R.transpose(-1, -2) + T_a_b[..., None, :3, 3]


def rotation_angle(R: torch.Tensor) -> torch.Tensor:
    """Angle (...,) [rad] of rotations (..., 3, 3), in [0, π], smooth away from 0 and π."""
    return so3_log(R).norm(dim=-1)


def distance(T_a: torch.Tensor, T_b: torch.Tensor, rotation_weight: float = 0.1) -> torch.Tensor:
    """The weighted SE(3) distance of the paper's ref. [32]: ‖t_a - t_b‖ + w · ∠(R_aᵀ R_b).

    `rotation_weight` w [m/rad] trades angle for length: with 0.1, 1 cm equals about 5.7°.
    """
    dt = (T_a[..., :3, 3] - T_b[..., :3, 3]).norm(dim=-1)
    dR = T_a[..., :3, :3].transpose(-1, -2) @ T_b[..., :3, :3]
    return dt + rotation_weight * rotation_angle(dR)


def to_position_quaternion(T: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(position (..., 3) [m], unit quaternion (..., 4) as x, y, z, w with w ≥ 0) of poses."""
    w = so3_log(T[..., :3, :3])
    theta = w.norm(dim=-1, keepdim=True)
    small = theta < 1e-8
    half = 0.5 * theta
    s = torch.where(small, 0.5 - theta**2 / 48, torch.sin(half) / theta.clamp(min=1e-8))
    q = torch.cat((s * w, torch.cos(half)), -1)
    return T[..., :3, 3], q


def from_position_quaternion(p: torch.Tensor, q_xyzw: torch.Tensor) -> torch.Tensor:
    """Poses (..., 4, 4) from positions (..., 3) and quaternions x, y, z, w (..., 4), normalised."""
    q = q_xyzw / q_xyzw.norm(dim=-1, keepdim=True)
    x, y, z, w = q.unbind(-1)
    R = torch.stack(
        (
            torch.stack((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)), -1),
            torch.stack((2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)), -1),
            torch.stack((2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)), -1),
        ),
        -2,
    )
    return from_rotation_translation(R, p)


def rigidity_error(T: torch.Tensor) -> torch.Tensor:
    """How far (...,) each matrix is from rigid: max of |RᵀR - I|, |det R - 1|, the last row."""
    R = T[..., :3, :3]
    eye = torch.eye(3, dtype=T.dtype, device=T.device)
    orth = (R.transpose(-1, -2) @ R - eye).abs().amax(dim=(-1, -2))
    det = ((R[..., 0] * torch.linalg.cross(R[..., 1], R[..., 2], dim=-1)).sum(-1) - 1).abs()
    last = (T[..., 3, :] - torch.tensor([0.0, 0, 0, 1], dtype=T.dtype)).abs().amax(-1)
    err = torch.maximum(torch.maximum(orth, det), last)
    return torch.where(torch.isfinite(T).all(-1).all(-1), err, torch.full_like(err, float("inf")))


def perturb(T: torch.Tensor, delta: torch.Tensor) -> torch.Tensor:
    """g' = g · Exp(δ): the optimizer's step in the tangent space."""
    return T @ exp(delta)


def perturb_at_zero(T: torch.Tensor, delta: torch.Tensor) -> torch.Tensor:
    """g · (I + [δ]^) for δ = 0: the value g and the first derivative of g · Exp(δ) at δ = 0.

    For gradients w.r.t. the tangent at the current grasps (the optimizer's inner steps) this
    is exact and a few operations, where `perturb` builds Exp(δ) with its series branches.
    """
    top = torch.cat((hat(delta[..., 3:]), delta[..., :3, None]), -1)  # (..., 3, 4)
    bottom = torch.zeros(*top.shape[:-2], 1, 4, dtype=top.dtype, device=top.device)
    return T + T @ torch.cat((top, bottom), -2)
