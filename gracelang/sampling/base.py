"""The grasp sampler interface (q0 of GRaCE-OPT)."""

from __future__ import annotations

from typing import Protocol

import torch

from gracelang.context import ObjectCloud
from gracelang.errors import GraceRuntimeError


class SamplingError(GraceRuntimeError):
    """The sampler found no candidate grasp on the object cloud."""

    def __init__(self, message: str, tried: int):
        self.tried = tried
        super().__init__(message)


class Sampler(Protocol):
    """Anything that draws grasps on an object cloud, deterministically for a seed."""

    def sample(self, cloud: ObjectCloud, n: int, seed: int) -> torch.Tensor:
        """Up to `n` grasps T_world_grasp (n', 4, 4) float64, n' >= 1, best effort n' = n."""
        ...
