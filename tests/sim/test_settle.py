"""Authoring: settling a draft scene moves floating objects to rest and round-trips to TOML."""

from __future__ import annotations

import numpy as np

from gracelang.scenes import load_scene, parse_scene
from gracelang.scenes.writer import scene_to_toml
from gracelang.sim.settle import settle_scene
from gracelang.sim.world import World

DRAFT = {
    "scene": {"name": "drop", "targets": ["can"]},
    "object": [{"name": "can", "kind": "can", "position": [0.5, 0.0, 0.05]}],
}


def test_settled_scene_rests_and_stays(tmp_path):
    settled = settle_scene(parse_scene(DRAFT, "test:drop"), seconds=1.0)
    z = settled.object("can").T_world_object[2, 3]
    assert abs(z) < 0.003  # fell 5 cm onto the floor
    path = tmp_path / "drop.toml"
    path.write_text(scene_to_toml(settled))
    with World(load_scene(path), with_robot=False) as world:
        world.settle(120)
        assert np.linalg.norm(world.object_pose("can")[:3, 3] - [0.5, 0.0, z]) < 0.002
