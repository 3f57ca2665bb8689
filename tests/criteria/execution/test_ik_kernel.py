"""The compiled IK iteration against the torch kinematics and SE(3) log it re-implements."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from gracelang.criteria.execution import ik_dls, ik_kernel, kinematics
from gracelang.criteria.execution.ik_dls import _kernel_chain
from gracelang.criteria.execution.robot import load_panda
from gracelang.geometry import se3


@pytest.fixture(scope="module")
def panda():
    return load_panda()


def random_q(panda, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(panda.chain.lower.numpy(), panda.chain.upper.numpy(), (n, 7))


def test_forward_matches_the_torch_chain(panda):
    q = random_q(panda, 30, 0)
    T, J = kinematics.fk_and_local_jacobian(panda.chain, torch.from_numpy(q))
    R, t, Jk = np.empty((3, 3)), np.empty(3), np.empty((6, 7))
    work = ik_kernel.workspace(7)
    for i in range(len(q)):
        ik_kernel.forward(_kernel_chain(panda.chain), q[i], R, t, Jk, work)
        assert np.allclose(R, T[i, :3, :3].numpy(), atol=1e-13)
        assert np.allclose(t, T[i, :3, 3].numpy(), atol=1e-13)
        assert np.allclose(Jk, J[i].numpy(), atol=1e-13)


@pytest.mark.parametrize("angle", [0.0, 1e-7, 1e-3, 0.5, 3.0, np.pi - 1e-6, np.pi])
def test_body_error_matches_se3_log(angle: float):
    """Every branch of log: zero, series, generic, and the axis read near and at π."""
    rng = np.random.default_rng(1)
    axis = rng.normal(size=(8, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    xi = torch.from_numpy(np.concatenate((rng.normal(size=(8, 3)) * 0.3, axis * angle), 1))
    T_a = se3.exp(torch.from_numpy(rng.normal(size=(8, 6))))
    T_b = T_a @ se3.exp(xi)
    expected = se3.log(se3.inverse(T_a) @ T_b).numpy()
    e = np.empty(6)
    for i in range(8):
        A, B = T_a[i].numpy(), T_b[i].numpy()
        ik_kernel.body_error(
            A[:3, :3].copy(), A[:3, 3].copy(), B[:3, :3].copy(), B[:3, 3].copy(), e
        )
        assert np.allclose(e, expected[i], atol=1e-9), (e, expected[i])


def test_dls_step_matches_the_formula_and_holds_masked_joints(panda):
    q = random_q(panda, 5, 2)
    _, J = kinematics.fk_and_local_jacobian(panda.chain, torch.from_numpy(q))
    e = np.random.default_rng(3).normal(size=(5, 6)) * 0.1
    A = J @ J.transpose(1, 2) + 1e-6 * torch.eye(6, dtype=J.dtype)  # λ = 1e-3
    step = J.transpose(1, 2) @ torch.linalg.solve(A, torch.from_numpy(e)[:, :, None])
    expected = step[..., 0].numpy()  # Jᵀ (J Jᵀ + λ² I)⁻¹ e
    dq, free = np.empty(7), np.ones(7)
    for i in range(5):
        ik_kernel.dls_step(J[i].numpy().copy(), e[i], 1e-6, free, dq)
        assert np.allclose(dq, expected[i], atol=1e-8)
    free[[1, 4]] = 0.0
    ik_kernel.dls_step(J[0].numpy().copy(), e[0], 1e-6, free, dq)
    assert dq[1] == 0.0 and dq[4] == 0.0 and np.abs(dq).max() > 0


def test_a_target_on_a_joint_limit_converges_in_few_iterations(panda):
    """The projected step: a target whose solution has joints 2 and 5 on their limits."""
    q_star = panda.q_ready.clone()
    q_star[1], q_star[4] = panda.chain.upper[1], panda.chain.lower[4]
    T = kinematics.fk(panda.chain, q_star[None])
    start = q_star + torch.tensor([0.0, -0.2, 0.1, 0.1, 0.25, 0.1, 0.0], dtype=torch.float64)
    result = ik_dls.solve(panda.chain, T, start[None])
    assert result.error.norm() < 1e-6
    assert int(result.iterations[0]) <= 10


def test_pose_terms_match_autograd_through_the_torch_chain(panda):
    """ω and its analytic gradient in the kernel against torch autograd; J J⁺ ≈ I."""
    q = torch.from_numpy(random_q(panda, 12, 4)).requires_grad_(True)
    _, J = kinematics.fk_and_local_jacobian(panda.chain, q)
    omega = kinematics.manipulability(J)
    (grad,) = torch.autograd.grad(omega.sum(), q)
    terms = ik_dls.pose_terms(panda.chain, q.detach(), 1e-6)
    assert torch.allclose(terms.omega, omega.detach(), rtol=1e-10)
    assert torch.allclose(terms.grad_omega, grad, rtol=1e-9, atol=1e-12)
    assert torch.allclose(terms.jacobian, J.detach(), atol=1e-13)
    assert torch.allclose(terms.jacobian @ terms.pinv, torch.eye(6, dtype=q.dtype), atol=1e-6)


def test_a_singular_configuration_has_zero_manipulability(panda):
    """Arm stretched straight up (all zeros but joint 4, which has q = 0 outside its limits)."""
    q = torch.zeros(1, 7, dtype=torch.float64)
    q[0, 3] = -1e-9
    q[0, 5] = 0.0
    _, J = kinematics.fk_and_local_jacobian(panda.chain, q)
    terms = ik_dls.pose_terms(panda.chain, q, 1e-6)
    assert float(terms.omega[0]) == pytest.approx(float(kinematics.manipulability(J)[0]), abs=1e-9)
    assert float(terms.omega[0]) < 1e-6
    assert torch.isfinite(terms.pinv).all() and torch.isfinite(terms.grad_omega).all()
