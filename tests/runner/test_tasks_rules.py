"""`rules/tasks.grace` serves both tasks: specialized by the perceived task, it finds the same
seed-0 grasps as `rules/handover.grace` on the shelf and `rules/use.grace` on the diner."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import gracelang
from gracelang import sim
from gracelang.runner.display import Display
from gracelang.runner.stages import perceive_scene

ROOT = Path(__file__).parents[2]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scene", "task", "rules"), [("shelf", "handover", "handover"), ("diner", "use", "use")]
)
def test_tasks_grace_gives_the_grasps_of_the_single_task_file(
    scene: str, task: str, rules: str
) -> None:
    with sim.build_world(scene, seed=0) as world:
        target = world.scene.target
        context = perceive_scene(Display(quiet=True), world, target, 0, task).context
    one_task = gracelang.compile_file(ROOT / "rules" / f"{rules}.grace")
    tasks = gracelang.compile_file(ROOT / "rules" / "tasks.grace")
    assert tasks.specialize(context).spec_hash == one_task.spec_hash
    fresh = [replace(context, cache={}) for _ in range(2)]  # no warm starts shared
    expected = gracelang.optimize(one_task, fresh[0], seed=0)
    got = gracelang.optimize(tasks, fresh[1], seed=0)
    np.testing.assert_allclose(got.grasps[:10].numpy(), expected.grasps[:10].numpy(), atol=1e-6)
    np.testing.assert_allclose(got.utility[:10], expected.utility[:10], atol=1e-6)
