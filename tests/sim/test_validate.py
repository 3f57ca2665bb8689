"""check_scene: a good built-in scene has no warnings; a floating, hidden target is reported."""

from __future__ import annotations

import pytest

from gracelang.scenes import builtin_scenes, parse_scene
from gracelang.sim.validate import check_scene


def test_builtin_scene_passes():
    report = check_scene("bowl_knife")
    assert report.warnings == []
    assert report.target_points["knife"] > 50


def test_floating_object_and_hidden_target_are_reported():
    scene = parse_scene(
        {
            "scene": {"name": "bad", "targets": ["can"]},
            "fixture": [{"type": "block", "position": [0.5, 0.0, 0.1], "size": [0.3, 0.3, 0.2]}],
            "object": [
                # a static can inside the block: no camera can see it
                {"name": "can", "kind": "can", "position": [0.5, 0.0, 0.03], "fixed": True},
                {"name": "mug", "kind": "mug", "position": [0.8, 0.0, 0.2]},  # in the air
            ],
        },
        "test:bad",
    )
    warnings = check_scene(scene).warnings
    assert len(warnings) == 2, warnings
    assert any("'mug' moved" in w for w in warnings)
    assert any("target 'can' is barely seen" in w for w in warnings)


@pytest.mark.slow
@pytest.mark.parametrize("name", builtin_scenes())
def test_every_builtin_scene_checks_clean(name):
    assert check_scene(name).warnings == []
