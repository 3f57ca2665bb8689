"""Generated scene families: seeded, valid without the simulator, and loadable by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gracelang.scenes import ObjectSpec, SceneError, load_scene
from gracelang.scenes.generate import FAMILIES, REACH, _footprint, mesh_footprint
from gracelang.scenes.meshes import read_mesh

NAMES = [f"{family}:{seed}" for family in FAMILIES for seed in range(8)]


@pytest.fixture(autouse=True)
def _cache(monkeypatch: pytest.MonkeyPatch, tmp_path) -> None:
    """Generated meshes go to a cache folder of the test's own."""
    monkeypatch.setenv("GRACELANG_CACHE", str(tmp_path / "cache"))


def _radius(spec: ObjectSpec) -> float:
    if spec.source is None:
        return _footprint(spec.kind)
    return mesh_footprint(read_mesh(spec.source.path).bounds)


@pytest.mark.parametrize("name", NAMES)
def test_a_generated_scene_is_valid(name: str) -> None:
    scene = load_scene(name)
    assert scene.name == name and scene.objects and len(scene.targets) == 1
    names = [o.name for o in scene.objects]
    assert len(set(names)) == len(names) and scene.target in names
    target = scene.object(scene.target).T_world_object[:3, 3]
    assert REACH[0] <= float(np.linalg.norm(target[:2])) <= REACH[1]
    for i, a in enumerate(scene.objects):  # footprints never overlap
        for b in scene.objects[i + 1 :]:
            gap = math.dist(a.T_world_object[:2, 3], b.T_world_object[:2, 3])
            assert gap > _radius(a) + _radius(b)
        assert math.dist(a.T_world_object[:2, 3], (0.0, 0.0)) > 0.2  # the base stays clear


def test_the_same_name_gives_the_same_scene_and_seeds_differ() -> None:
    first, again, other = (load_scene(n) for n in ("gen-shelf:3", "gen-shelf:3", "gen-shelf:4"))
    poses = [o.T_world_object for o in first.objects]
    assert all(
        np.array_equal(p, o.T_world_object) for p, o in zip(poses, again.objects, strict=True)
    )
    assert [f.size for f in first.fixtures] != [f.size for f in other.fixtures]


def test_a_shelf_family_varies_boards_and_turns() -> None:
    shelves = [load_scene(f"gen-shelf:{seed}").fixtures[0] for seed in range(20)]
    assert {len(s.boards) for s in shelves} == {1, 2, 3}
    yaws = [math.atan2(s.T_world_fixture[1, 0], s.T_world_fixture[0, 0]) for s in shelves]
    assert max(abs(y) for y in yaws) > math.radians(40)


def test_an_unknown_family_is_a_clear_error() -> None:
    with pytest.raises(SceneError, match="FAMILY:SEED"):
        load_scene("gen-kitchen:1")
