"""Batched forward kinematics, Jacobians and manipulability of a `SerialChain`, in torch.

Everything is in the robot base frame. Rotations and translations are carried separately (3×3 and
3-vectors) because that halves the work of 4×4 products. All functions are differentiable in q,
so the manipulability's gradient (which needs second derivatives of the kinematics) comes from
autograd.
"""

from __future__ import annotations

import torch

from gracelang.criteria.execution.chain import SerialChain

_EPS = 1e-12  # regularisation of J Jᵀ in `manipulability`


def _rotate_about(R: torch.Tensor, axis: int, q: torch.Tensor) -> torch.Tensor:
    """R @ R_axis(q) for R (B, 3, 3) and angles q (B,), touching only two columns."""
    c, s = torch.cos(q)[:, None], torch.sin(q)[:, None]
    i, j = ((1, 2), (2, 0), (0, 1))[axis]
    ci, cj = R[:, :, i], R[:, :, j]
    cols = [R[:, :, 0], R[:, :, 1], R[:, :, 2]]
    cols[i] = c * ci + s * cj
    cols[j] = -s * ci + c * cj
    return torch.stack(cols, -1)


def link_frames(chain: SerialChain, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Rotations (B, n, 3, 3) and origins (B, n, 3) of the n joint frames after their joint's
    rotation, i.e. the frames of the links `panda_link1` .. `panda_link7`, in the base frame."""
    B = q.shape[0]
    P = chain.placements.to(q.dtype)
    R = torch.eye(3, dtype=q.dtype).expand(B, 3, 3)
    t = torch.zeros(B, 3, dtype=q.dtype)
    rotations, origins = [], []
    for k, axis in enumerate(chain.axes):
        t = t + R @ P[k, :3, 3]
        R = _rotate_about(R @ P[k, :3, :3], axis, q[:, k])
        rotations.append(R)
        origins.append(t)
    return torch.stack(rotations, 1), torch.stack(origins, 1)


def forward(chain: SerialChain, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Joint axes (B, n, 3), joint origins (B, n, 3) and the target frame pose (B, 4, 4).

    All in the base frame; q is (B, n) [rad]. A joint's rotation leaves its own axis in place,
    so the axis is that column of its link's frame.
    """
    R, t = link_frames(chain, q)
    axes = torch.stack([R[:, k, :, axis] for k, axis in enumerate(chain.axes)], 1)
    F = chain.T_last_frame.to(q.dtype)
    R_last = R[:, -1]
    top = torch.cat((R_last @ F[:3, :3], (t[:, -1] + R_last @ F[:3, 3])[:, :, None]), -1)
    bottom = torch.tensor([[0.0, 0.0, 0.0, 1.0]], dtype=q.dtype).expand(q.shape[0], 1, 4)
    return axes, t, torch.cat((top, bottom), 1)


def fk(chain: SerialChain, q: torch.Tensor) -> torch.Tensor:
    """T_base_frame (B, 4, 4) of the target frame for configurations q (B, n)."""
    return forward(chain, q)[2]


def jacobian_world_aligned(
    axes: torch.Tensor, origins: torch.Tensor, T_base_frame: torch.Tensor
) -> torch.Tensor:
    """Frame Jacobian (B, 6, n), linear rows first, at the frame origin, base-aligned axes."""
    lever = T_base_frame[:, None, :3, 3] - origins  # (B, n, 3)
    linear = torch.linalg.cross(axes, lever, dim=-1)
    return torch.cat((linear, axes), -1).transpose(1, 2)


def jacobian_local(
    axes: torch.Tensor, origins: torch.Tensor, T_base_frame: torch.Tensor
) -> torch.Tensor:
    """Frame Jacobian (B, 6, n) in the frame's own axes (Pinocchio's LOCAL)."""
    J = jacobian_world_aligned(axes, origins, T_base_frame)
    Rt = T_base_frame[:, :3, :3].transpose(1, 2)
    return torch.cat((Rt @ J[:, :3], Rt @ J[:, 3:]), 1)


def fk_and_local_jacobian(chain: SerialChain, q: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """(T_base_frame (B, 4, 4), local Jacobian (B, 6, n)) in one pass."""
    axes, origins, T = forward(chain, q)
    return T, jacobian_local(axes, origins, T)


def manipulability(J: torch.Tensor) -> torch.Tensor:
    """Yoshikawa's ω = sqrt(det(J Jᵀ)) (B,), the same in local and base-aligned axes.

    Computed as Π diag(L) of a Cholesky factor of J Jᵀ + εI (ε = 1e-12, a relative change of
    under 1e-6 for any ω the thresholds care about), so that the value and its gradient stay
    finite at and near singular configurations. Rows whose factorisation still fails are
    replaced by the identity before differentiating and reported as ω = 0.
    """
    JJt = J @ J.transpose(1, 2) + _EPS * torch.eye(J.shape[1], dtype=J.dtype)
    with torch.no_grad():
        ok = torch.linalg.cholesky_ex(JJt)[1] == 0
    eye = torch.eye(J.shape[1], dtype=J.dtype).expand_as(JJt)
    L = torch.linalg.cholesky(torch.where(ok[:, None, None], JJt, eye))
    omega = torch.diagonal(L, dim1=1, dim2=2).prod(-1)
    return torch.where(ok, omega, torch.zeros_like(omega))
