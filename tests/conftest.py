"""Shared fixtures: a registry with simple torch criteria, for tests of the compiler alone."""

from __future__ import annotations

import pytest
import torch

from gracelang.criteria.base import Criterion
from gracelang.criteria.registry import Registry
from gracelang.schema.params import Param


def make_test_registry() -> Registry:
    """`test.height`: logit = sharpness * (z - height); `test.upright`: approach axis vs -z."""
    registry = Registry(builtins={})
    registry._loaded = True  # no built-in backends, no entry points

    @registry.register("test.height")
    class Height(Criterion):
        """Grasp origin above a height."""

        params = (
            Param("height", "length", 0.0, "threshold height"),
            Param("sharpness", "number", 10.0, "slope", 0.0, None, low_open=True),
        )

        def logits(self, T_world_grasp: torch.Tensor, context: object) -> torch.Tensor:
            z = T_world_grasp[:, 2, 3]
            return self.settings["sharpness"] * (z - self.settings["height"])

    @registry.register("test.upright")
    class Upright(Criterion):
        """Approach axis pointing down."""

        params = (Param("sharpness", "number", 5.0, "slope", 0.0, None, low_open=True),)

        def logits(self, T_world_grasp: torch.Tensor, context: object) -> torch.Tensor:
            return self.settings["sharpness"] * (-T_world_grasp[:, 2, 2])

    return registry


@pytest.fixture
def test_registry() -> Registry:
    return make_test_registry()
