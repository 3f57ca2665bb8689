"""The stability network: a small PointNet over object points and gripper control points.

Every object point, in the grasp frame, becomes a 7-vector (position relative to the closing
region scaled by `SCALE`, outward unit normal, indicator 0); a shared two-layer MLP lifts each
to `features` features and a max-pool over the set gives the grasp's descriptor; a
second MLP turns it into one logit. The gripper's control points (fingertips, pads, palm; as in
6-DoF GraspNet's evaluator) join the set with indicator 1. In the grasp frame they never move, so
their pooled features are computed once per call rather than once per grasp.
"""

from __future__ import annotations

import torch
from torch import nn

from gracelang.criteria.stability.features import region_center
from gracelang.geometry.gripper import DEFAULT, GripperModel

SCALE = 0.04  # [m] positions are divided by this (about half the opening)
IN_FEATURES = 7
CHUNK = 32  # grasps per slice: keeps the (chunk, points, features) activations in cache


def control_points(hand: GripperModel = DEFAULT) -> torch.Tensor:
    """(C, 3) [m] gripper control points in the grasp frame: pads, tips, finger roots, palm."""
    half, mount, tcp = hand.max_opening / 2, hand.finger_mount, hand.tcp_offset
    rows = [(x, 0.0, z) for x in (-half, half) for z in (mount, mount + 0.5 * (tcp - mount), tcp)]
    rows += [(0.0, 0.0, mount), (0.0, 0.0, 0.0)]
    return torch.tensor(rows, dtype=torch.float32)


class StabilityNet(nn.Module):
    """Logits (B,) from object points (B, K, 3) [m] and normals (B, K, 3), grasp frame, for
    the gripper `hand` (its closing region's centre and control points; the Panda's by
    default). The hand is geometry, not weights: the state dict holds only the layers."""

    def __init__(
        self, width: int = 8, features: int = 32, hidden: int = 32, hand: GripperModel = DEFAULT
    ):
        super().__init__()
        self.width, self.features, self.hidden = width, features, hidden
        self.first = nn.Linear(IN_FEATURES, width)
        self.second = nn.Linear(width, features)
        self.head = nn.Sequential(nn.Linear(features, hidden), nn.ReLU(), nn.Linear(hidden, 1))
        self.register_buffer("control", control_points(hand), persistent=False)
        self.register_buffer("centre", region_center(hand), persistent=False)

    def _first_affine(self) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """The first layer on object points as p·Wₚ + n·Wₙ + b (region centre, scale and the
        zero indicator folded in): Wₚ (3, width), Wₙ (3, width), b (width,)."""
        W = self.first.weight  # (width, 7)
        Wp, Wn = (W[:, :3] / SCALE).T, W[:, 3:6].T
        return Wp, Wn, self.first.bias - self.get_buffer("centre").to(W.dtype) @ Wp

    def point_features(self, points: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        """(..., features) per-point features of object points (..., 3) and normals (..., 3)."""
        Wp, Wn, b = self._first_affine()
        return torch.relu(self.second(torch.relu(points @ Wp + normals @ Wn + b)))

    def forward_world(
        self, T_world_grasp: torch.Tensor, pool: torch.Tensor, index: torch.Tensor
    ) -> torch.Tensor:
        """Logits (B,) from grasps (B, 4, 4), the *world-frame* pool (M, 6) (position, normal)
        and each grasp's selected pool rows `index` (B, K): the same maths as `forward`.

        The grasp-frame transform is folded into a per-grasp first layer,
        q·(R Wₚ) + n·(R Wₙ) + (b − t·R Wₚ), so points are never transformed one by one. The
        second layer's bias and ReLU commute with the max-pool, so they run on the pooled
        (B, features) only. Slices of `CHUNK` grasps keep the activations in cache.
        """
        dtype = self.first.weight.dtype
        R, t = T_world_grasp[:, :3, :3].to(dtype), T_world_grasp[:, :3, 3].to(dtype)
        Wp, Wn, b = self._first_affine()
        RWp = R @ Wp  # (B, 3, width)
        bias = (b - (t[:, None] @ RWp)[:, 0]).reshape(-1)  # (B·width,)
        A = torch.cat((RWp, R @ Wn), 1).transpose(0, 1).reshape(6, -1)  # (6, B·width)
        pool, width = pool.to(dtype), self.width
        pooled = torch.cat(
            [
                self._max_second(
                    pool, A[:, s * width : e * width], bias[s * width : e * width], index[s:e]
                )
                for s, e in _slices(len(index), CHUNK)
            ]
        )  # (B, features)
        pooled = (pooled + self.second.bias).relu_()
        return self.head(torch.maximum(pooled, self.control_features()))[:, 0]

    def _max_second(
        self, pool: torch.Tensor, A: torch.Tensor, bias: torch.Tensor, index: torch.Tensor
    ) -> torch.Tensor:
        """(b, features) max over each grasp's selected points of the second layer, before its
        bias. The first layer runs on the whole pool (M, 6) as one product with every grasp's
        weights A (6, b·width): a single large product beats b small ones on selected points.

        With gradients, the max-pool is found without them and only its winners, one point per
        grasp and feature, are recomputed differentiably: the same value and gradient (a max
        passes its gradient to the winner alone) from a graph a sixteenth the size.
        """
        b, K = index.shape
        M = pool.shape[0]
        grad = torch.is_grad_enabled() and A.requires_grad
        with torch.no_grad():
            h_all = torch.addmm(bias, pool, A)  # (M, b·width): every pool point in every frame
            rows = (index * b + torch.arange(b)[:, None]).view(-1)  # (b·K,) rows of (M·b, width)
            h = h_all.view(M * b, self.width).index_select(0, rows).relu_()  # (b·K, width)
            z = torch.mm(h, self.second.weight.T).view(b, K, -1)  # (b, K, features)
            if not grad:
                return z.amax(1)
            winners = index.gather(1, z.argmax(1))  # (b, features) pool rows
        weights = A.reshape(6, b, self.width).permute(1, 0, 2)  # (b, 6, width)
        h_win = torch.baddbmm(bias.view(b, 1, self.width), pool[winners], weights).relu()
        return (h_win * self.second.weight).sum(-1)  # (b, features)

    def control_features(self) -> torch.Tensor:
        """(features,) pooled features of the gripper's control points (indicator 1, normal 0)."""
        control = self.get_buffer("control")  # (C, 3) [m], registered in __init__
        rel = (control - self.get_buffer("centre").to(control.dtype)) / SCALE
        x = torch.cat((rel, torch.zeros_like(rel), torch.ones_like(rel[:, :1])), -1)
        return torch.relu(self.second(torch.relu(self.first(x)))).amax(0)

    def forward(self, points: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        dtype = self.first.weight.dtype
        pooled = self.point_features(points.to(dtype), normals.to(dtype)).amax(-2)  # (B, features)
        pooled = torch.maximum(pooled, self.control_features())
        return self.head(pooled)[:, 0]


def _slices(n: int, size: int) -> list[tuple[int, int]]:
    """(start, end) of consecutive slices of at most `size` out of `n`."""
    return [(s, min(s + size, n)) for s in range(0, n, size)]
