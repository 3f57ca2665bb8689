"""Grasps for the stability dataset: simple antipodal pairs on the cloud and perturbations of them.

The perturbed half makes failures as common as successes. Everything is numpy and seeded; grasps
are in the object frame with gracelang's grasp convention (+z approach, +x closing). The gripper
(its opening, TCP depth, boxes and pre-grasp distance) is a `GripperModel`, the Panda's by
default.
"""

from __future__ import annotations

import numpy as np

from gracelang.geometry.gripper import DEFAULT, GripperModel

PAIR_COSINE = np.cos(np.radians(25.0))  # the pair's normals oppose within 25°
LINE_TOLERANCE = 0.004  # [m] the partner lies this close to the line along -n_i
MIN_WIDTH = 0.001  # [m] narrowest pair
DEPTH_RANGE = (-0.025, 0.012)  # [m] pair centre along z relative to the TCP (negative: deeper)
PERTURB_TRANSLATION = 0.012  # [m] std of the tangent translation of a perturbed grasp
PERTURB_ROTATION = 0.3  # [rad] std of the tangent rotation of a perturbed grasp
APPROACH_CANDIDATES = 12  # approach angles tried about each closing axis


def antipodal_pairs(
    points: np.ndarray,
    normals: np.ndarray,
    n: int,
    rng: np.random.Generator,
    hand: GripperModel = DEFAULT,
) -> tuple[np.ndarray, np.ndarray]:
    """Up to n (centre (n, 3), closing axis (n, 3)) of point pairs with opposing normals."""
    centres, axes = [], []
    for _ in range(20):  # rounds of candidates, vectorised inside; stops when n are found
        i = rng.choice(len(points), size=4 * n)
        inward = -normals[i]  # (C, 3)
        v = points[None, :, :] - points[i][:, None, :]  # (C, N, 3)
        along = np.einsum("cnk,ck->cn", v, inward)
        perp = np.linalg.norm(v - along[..., None] * inward[:, None, :], axis=-1)
        opposed = np.einsum("nk,ck->cn", normals, inward) > PAIR_COSINE
        ok = (
            (along > MIN_WIDTH)
            & (along < hand.max_opening - 0.004)
            & (perp < LINE_TOLERANCE)
            & opposed
        )
        rows = np.flatnonzero(ok.any(axis=1))
        for r in rows:
            j = rng.choice(np.flatnonzero(ok[r]))
            centres.append((points[i[r]] + points[j]) / 2)
            axes.append(_unit(points[j] - points[i[r]]))
        if len(centres) >= n:
            break
    return np.array(centres[:n]).reshape(-1, 3), np.array(axes[:n]).reshape(-1, 3)


def grasps_from_pairs(
    centres: np.ndarray, axes: np.ndarray, rng: np.random.Generator, hand: GripperModel = DEFAULT
) -> np.ndarray:
    """Candidates (n, A, 4, 4): closing along each axis, A random approaches about it, one depth."""
    n = len(centres)
    x = axes * rng.choice([-1.0, 1.0], size=(n, 1))
    helper = np.where(np.abs(x[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    e1 = _unit(np.cross(x, helper))
    e2 = np.cross(x, e1)
    depth = rng.uniform(*DEPTH_RANGE, size=(n, 1))
    theta = rng.uniform(0, 2 * np.pi, size=(n, APPROACH_CANDIDATES, 1))
    z = np.cos(theta) * e1[:, None] + np.sin(theta) * e2[:, None]  # (n, A, 3)
    xs = np.broadcast_to(x[:, None], z.shape)
    T = np.tile(np.eye(4), (n, APPROACH_CANDIDATES, 1, 1))
    T[..., :3, :3] = np.stack([xs, np.cross(z, xs), z], axis=-1)
    T[..., :3, 3] = centres[:, None] - (hand.tcp_offset + depth[:, None]) * z
    return T


def choose_clear(
    T: np.ndarray, points: np.ndarray, rng: np.random.Generator, hand: GripperModel = DEFAULT
) -> np.ndarray:
    """(n, 4, 4): per row of candidates (n, A, 4, 4), a random one whose approach sweep is clear.

    Grasps that collide on the way in are easy failures; preferring clear approaches keeps the
    dataset about the harder question of whether the object holds. Rows with none clear keep any.
    """
    hits = sweep_hits(T.reshape(-1, 4, 4), points, hand).reshape(T.shape[:2])  # (n, A)
    score = rng.random(hits.shape) + 2.0 * (hits == 0)
    return T[np.arange(len(T)), score.argmax(axis=1)]


def sweep_hits(
    T_object_grasp: np.ndarray, points: np.ndarray, hand: GripperModel = DEFAULT
) -> np.ndarray:
    """(B,) how many cloud points the open hand's boxes sweep through on the straight approach."""
    R, t = T_object_grasp[:, :3, :3], T_object_grasp[:, :3, 3]
    p = np.einsum("bji,bnj->bni", R, points[None] - t[:, None])  # (B, N, 3) grasp frame
    count = np.zeros(len(T_object_grasp), np.int64)
    for box in hand.hand_boxes(hand.max_opening, padding=0.001):
        lo = box.center - box.half_extents - np.array([0, 0, hand.pregrasp_distance])
        hi = box.center + box.half_extents
        count += ((p > lo) & (p < hi)).all(axis=-1).sum(axis=-1)
    return count


def perturb(T: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """g · Exp(δ) with δ Gaussian in the tangent space (rotation about the grasp's own axes)."""
    n = len(T)
    v = rng.normal(0.0, PERTURB_TRANSLATION, size=(n, 3))
    w = rng.normal(0.0, PERTURB_ROTATION, size=(n, 3))
    D = np.tile(np.eye(4), (n, 1, 1))
    D[:, :3, :3] = _rodrigues(w)
    D[:, :3, 3] = v
    return T @ D


def sample_grasps(
    points: np.ndarray,
    normals: np.ndarray,
    n: int,
    rng: np.random.Generator,
    hand: GripperModel = DEFAULT,
) -> tuple[np.ndarray, np.ndarray]:
    """n grasps (n, 4, 4), the first half antipodal and the rest perturbed; and a perturbed flag."""
    n_pairs = n - n // 2
    centres, axes = antipodal_pairs(points, normals, n_pairs, rng, hand)
    if len(centres) == 0:  # nothing antipodal: random closing axes through random points
        centres = points[rng.choice(len(points), size=n_pairs)]
        axes = _unit(rng.normal(size=(n_pairs, 3)))
    base = choose_clear(grasps_from_pairs(centres, axes, rng, hand), points, rng, hand)
    parents = base[rng.choice(len(base), size=n - len(base))]
    T = np.concatenate([base, perturb(parents, rng)])
    flag = np.concatenate([np.zeros(len(base), bool), np.ones(len(parents), bool)])
    return T, flag


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rodrigues(w: np.ndarray) -> np.ndarray:
    theta = np.linalg.norm(w, axis=-1)[:, None, None]
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    K = K - K.transpose(0, 2, 1)
    safe = np.maximum(theta, 1e-12)
    return np.eye(3) + np.sin(theta) / safe * K + (1 - np.cos(theta)) / safe**2 * (K @ K)
