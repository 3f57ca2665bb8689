"""Batched SE(3): round trips, group laws, the distance, and gradients at the awkward points."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from scipy.spatial.transform import Rotation

from gracelang.geometry import se3


@pytest.fixture(autouse=True)
def _float64():
    """float64 by default inside this module only (a module-level switch would leak)."""
    previous = torch.get_default_dtype()
    torch.set_default_dtype(torch.float64)
    yield
    torch.set_default_dtype(previous)


def _random_tangents(n: int, seed: int, max_angle: float = 3.0) -> torch.Tensor:
    g = torch.Generator().manual_seed(seed)
    v = torch.randn(n, 3, generator=g)
    axis = torch.nn.functional.normalize(torch.randn(n, 3, generator=g), dim=-1)
    angle = torch.rand(n, 1, generator=g) * max_angle
    return torch.cat((v, axis * angle), -1)


def test_exp_log_round_trip_including_identity_and_near_pi():
    xi = _random_tangents(200, 0)
    xi[0] = 0.0
    xi[1, 3:] = torch.tensor([math.pi - 1e-9, 0.0, 0.0])
    xi[2, 3:] = torch.tensor([0.0, 1e-9, 0.0])
    xi[3, 3:] = torch.tensor([1.0, -1.0, 1.0]) / math.sqrt(3) * (math.pi - 1e-3)
    back = se3.log(se3.exp(xi))
    assert torch.allclose(back, xi, atol=1e-7)


def test_exp_matches_scipy_rotation():
    xi = _random_tangents(50, 1)
    R_ref = Rotation.from_rotvec(xi[:, 3:].numpy()).as_matrix()
    assert np.allclose(se3.exp(xi)[:, :3, :3].numpy(), R_ref, atol=1e-12)


def test_compose_inverse_and_transform_points():
    T = se3.exp(_random_tangents(20, 2))
    eye = torch.eye(4).expand(20, 4, 4)
    assert torch.allclose(se3.compose(T, se3.inverse(T)), eye, atol=1e-12)
    pts = torch.randn(20, 7, 3)
    homo = torch.cat((pts, torch.ones(20, 7, 1)), -1)
    ref = (T @ homo.transpose(-1, -2)).transpose(-1, -2)[..., :3]
    assert torch.allclose(se3.transform_points(T, pts), ref, atol=1e-12)


def test_quaternion_round_trip_and_convention_xyzw():
    T = se3.exp(_random_tangents(100, 3))
    p, q = se3.to_position_quaternion(T)
    assert torch.allclose(p, T[:, :3, 3])
    ref = Rotation.from_matrix(T[:, :3, :3].numpy()).as_quat()  # scipy is x, y, z, w
    ref = ref * np.sign(ref[:, 3:4])
    assert np.allclose(q.numpy(), ref, atol=1e-9)
    assert torch.allclose(se3.from_position_quaternion(p, q), T, atol=1e-12)


def test_distance_is_weighted_translation_plus_angle():
    T = se3.exp(_random_tangents(10, 4))
    xi = torch.zeros(10, 6)
    xi[:, 0] = 0.03
    xi[:, 5] = 0.2
    T2 = se3.perturb(T, xi)  # body frame: rotation about z, translation along x (rotated by V)
    d = se3.distance(T, T2, rotation_weight=0.1)
    dt = (T2[:, :3, 3] - T[:, :3, 3]).norm(dim=-1)
    assert torch.allclose(d, dt + 0.1 * 0.2, atol=1e-12)
    assert torch.allclose(se3.distance(T, T), torch.zeros(10), atol=1e-7)


@pytest.mark.parametrize("angle", [0.0, 1e-8, 0.5, 2.0])
def test_gradients_of_exp_log_are_finite_and_match_finite_differences(angle):
    xi = torch.tensor([[0.1, -0.2, 0.3, angle, 0.0, 0.0]], requires_grad=True)
    assert torch.autograd.gradcheck(lambda x: se3.log(se3.exp(x) @ se3.exp(x)), (xi,))


def test_rigidity_error_flags_bad_matrices():
    T = se3.exp(_random_tangents(4, 5))
    T[1, :3, :3] *= 1.1
    T[2, 0, 0] = float("nan")
    T[3, :3, :3] = -T[3, :3, :3]  # a reflection
    err = se3.rigidity_error(T)
    assert err[0] < 1e-12 and (err[1:] > 0.1).all()


def test_perturb_at_zero_has_the_value_and_first_derivative_of_perturb() -> None:
    gen = torch.Generator().manual_seed(5)
    T = se3.exp(torch.randn(6, 6, dtype=torch.float64, generator=gen))
    points = torch.randn(6, 4, 3, dtype=torch.float64, generator=gen)

    def gradient(perturb):  # of a nonlinear function of the perturbed poses, at δ = 0
        delta = torch.zeros(6, 6, dtype=torch.float64, requires_grad=True)
        moved = se3.transform_points(perturb(T, delta)[:, None], points)
        value = (moved.sin() * moved).sum()
        return torch.autograd.grad(value, delta)[0], perturb(T, delta.detach())

    exact, value = gradient(se3.perturb)
    fast, fast_value = gradient(se3.perturb_at_zero)
    assert torch.equal(fast_value, T)
    assert torch.allclose(value, T, atol=1e-15)
    assert torch.allclose(fast, exact, atol=1e-12)
