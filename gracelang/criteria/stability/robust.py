"""Robustness of a stability score: the mean p over a stencil of small moves of the grasp.

A grasp that holds only where it is put fails under a centimetre of perception error or a
misjudged yaw. With `shift` and `turn` set, a stability criterion scores the grasp by the mean
of its p over the grasp itself, the grasp moved `shift` both ways along each of its axes and
turned `turn` both ways about its approach (+z, through the TCP): the probability that it holds
when placed at one of those poses at random. The mean of sigmoids is smooth, so the gradient
flows to the grasp through every pose of the stencil; the cost is one evaluation per pose.
"""

from __future__ import annotations

import math

import torch


def stencil(shift: float, turn: float, dtype: torch.dtype = torch.float64) -> torch.Tensor:
    """(K, 4, 4) moves in the grasp frame: the identity first, then ±`shift` [m] along x, y, z
    (if > 0) and ±`turn` [rad] about z (if > 0); K = 1, 7, 3 or 9."""
    moves = [torch.eye(4, dtype=dtype)]
    if shift > 0:
        for axis in range(3):
            for sign in (1.0, -1.0):
                T = torch.eye(4, dtype=dtype)
                T[axis, 3] = sign * shift
                moves.append(T)
    if turn > 0:
        for sign in (1.0, -1.0):
            c, s = math.cos(sign * turn), math.sin(sign * turn)
            T = torch.eye(4, dtype=dtype)
            T[0, 0], T[0, 1], T[1, 0], T[1, 1] = c, -s, s, c
            moves.append(T)
    return torch.stack(moves)


def moved(T_world_grasp: torch.Tensor, moves: torch.Tensor) -> torch.Tensor:
    """(B·K, 4, 4): each grasp (B, 4, 4) under each move (K, 4, 4), grasp-major."""
    return (T_world_grasp[:, None] @ moves.to(T_world_grasp.dtype)[None]).reshape(-1, 4, 4)


def mean_probability_logit(logits: torch.Tensor) -> torch.Tensor:
    """(B,) the logit of the mean of σ over the last axis of `logits` (B, K), computed in log
    space: log mean σ(z) − log mean σ(−z)."""
    return torch.logsumexp(torch.nn.functional.logsigmoid(logits), -1) - torch.logsumexp(
        torch.nn.functional.logsigmoid(-logits), -1
    )
