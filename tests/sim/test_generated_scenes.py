"""Generated scenes pass the scene check: they settle, the arm is clear, the target is seen."""

from __future__ import annotations

import pytest

from gracelang.scenes.generate import FAMILIES
from gracelang.sim.validate import check_scene


@pytest.mark.parametrize("name", [f"{family}:{seed}" for family in FAMILIES for seed in (0, 1)])
def test_generated_scene_passes_the_scene_check(name: str) -> None:
    assert check_scene(name).warnings == []


@pytest.mark.slow
@pytest.mark.parametrize("name", [f"{family}:{seed}" for family in FAMILIES for seed in range(40)])
def test_every_generated_scene_of_the_benchmark_passes_the_scene_check(name: str) -> None:
    assert check_scene(name).warnings == []
