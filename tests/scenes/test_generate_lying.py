"""gen-lying: a thin shape lying on a table as the target, from the seed alone, in reach."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gracelang.experiments.scenesets import expand_scenes
from gracelang.scenes import load_scene
from gracelang.scenes.generate import REACH
from gracelang.scenes.mesh_shapes import LYING_THIN
from gracelang.scenes.meshes import read_mesh

ROOT = Path(__file__).resolve().parents[2]
SHAPES = {maker.__name__ for maker in LYING_THIN}


@pytest.fixture(autouse=True)
def cache(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> Path:
    """Generated meshes go to a cache folder of the test's own."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("GRACELANG_CACHE", str(folder))
    return folder


@pytest.mark.parametrize("seed", range(12))
def test_the_target_is_a_thin_shape_lying_in_reach(seed: int) -> None:
    scene = load_scene(f"gen-lying:{seed}")
    target = scene.object(scene.target)
    assert target.name in SHAPES and target.source is not None
    mesh = read_mesh(target.source.path)
    length, width, height = mesh.extents  # long along x, lying: at most 4 cm high and wide
    assert 0.07 <= length <= 0.21 and width <= 0.04 and height <= 0.04
    assert REACH[0] <= float(np.linalg.norm(target.T_world_object[:2, 3])) <= REACH[1]
    assert [p.name for p in target.source.parts] == ["body"]  # task regions can be scored
    assert len(scene.objects) >= 2 and all(o.source is None for o in scene.objects[1:])


def test_the_same_name_gives_the_same_scene_and_mesh_file(cache: Path) -> None:
    first, again, other = (load_scene(n) for n in ("gen-lying:5", "gen-lying:5", "gen-lying:6"))
    assert [o.name for o in first.objects] == [o.name for o in again.objects]
    for a, b in zip(first.objects, again.objects, strict=True):
        assert np.array_equal(a.T_world_object, b.T_world_object)
    assert first.objects[0].source == again.objects[0].source
    path = Path(first.objects[0].source.path)
    assert path.parent == cache / "generated_meshes" and path.is_file()
    assert first.description != other.description


def test_seeds_draw_every_thin_shape() -> None:
    assert {load_scene(f"gen-lying:{seed}").target for seed in range(30)} == SHAPES


def test_a_seed_range_names_the_family() -> None:
    assert expand_scenes(["gen-lying:0-2"]) == ["gen-lying:0", "gen-lying:1", "gen-lying:2"]


def test_the_scene_loads_without_the_simulator(cache: Path) -> None:
    probe = (
        "import sys; from gracelang.scenes import load_scene; load_scene('gen-lying:3'); "
        "print([m for m in ('pybullet', 'torch') if m in sys.modules])"
    )
    env = {"GRACELANG_CACHE": str(cache), "PATH": "", "PYTHONPATH": str(ROOT)}
    done = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, env=env, capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "[]"
