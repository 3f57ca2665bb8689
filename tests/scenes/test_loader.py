"""Scene files: built-ins load, malformed files give errors naming file, key and expectation."""

from __future__ import annotations

import re

import numpy as np
import pytest

from gracelang.errors import GraceRuntimeError
from gracelang.scenes import Scene, SceneError, builtin_scenes, load_scene
from gracelang.scenes.writer import scene_to_toml

MINIMAL = """
[scene]
targets = ["mug"]

[[fixture]]
type = "table"
position = [0.6, 0, 0]
size = [0.6, 0.8]

[[object]]
name = "mug"
kind = "mug"
position = [0.5, 0, 0]
"""


def write(tmp_path, text, name="scene.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_builtins_include_the_paper_scenes():
    assert {"shelf", "diner", "box", "bowl", "diner_blocked"} <= set(builtin_scenes())


@pytest.mark.parametrize("name", builtin_scenes())
def test_every_builtin_loads_with_typed_content(name):
    scene = load_scene(name)
    assert isinstance(scene, Scene)
    assert scene.source == f"builtin:{name}"
    assert scene.targets and all(scene.object(t) for t in scene.targets)
    assert scene.fixtures
    for obj in scene.objects:
        assert obj.T_world_object.shape == (4, 4)


def test_box_scene_has_ten_items_and_diner_has_forks_and_scissors():
    assert len(load_scene("box").objects) == 10
    kinds = {o.kind for o in load_scene("diner").objects}
    assert {"bowl", "fork", "pan", "spatula"} <= kinds
    assert {"fork", "scissors"} <= {o.kind for o in load_scene("diner_blocked").objects}


def test_user_file_loads(tmp_path):
    scene = load_scene(write(tmp_path, MINIMAL))
    assert scene.name == "scene"
    assert scene.target == "mug"
    assert scene.robot.T_world_base == pytest.approx(np.eye(4))


def test_unknown_name_lists_the_builtins():
    with pytest.raises(SceneError) as info:
        load_scene("kitchen")
    assert "kitchen" in str(info.value) and "shelf" in str(info.value)
    assert isinstance(info.value, GraceRuntimeError)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(SceneError, match=r"nope\.toml.*existing scene file"):
        load_scene(tmp_path / "nope.toml")


@pytest.mark.parametrize(
    ("old", "new", "key", "expected"),
    [
        ('kind = "mug"', 'kind = "mugg"', "object[0].kind", "one of the object kinds"),
        ("position = [0.5, 0, 0]", "position = [0.5, 0]", "object[0].position", "3 numbers"),
        ("position = [0.5, 0, 0]", 'position = "here"', "object[0].position", "3 numbers"),
        ('targets = ["mug"]', 'targets = ["cup"]', "scene.targets", "object names (mug)"),
        ('type = "table"', 'type = "desk"', "fixture[0].type", "one of table, shelf"),
        ("size = [0.6, 0.8]", "size = [0.6, -0.8]", "fixture[0].size", "all positive"),
        (
            'name = "mug"',
            'name = "mug"\nparams = { radius = "big" }',
            "object[0].params.radius",
            "a number",
        ),
        (
            'name = "mug"',
            'name = "mug"\nparams = { colour = 1 }',
            "object[0].params.colour",
            "one of the keys height, radius",
        ),
        ('name = "mug"', 'name = "mug"\nmass = 1', "object[0].mass", "one of the keys"),
    ],
)
def test_malformed_file_names_file_key_and_expectation(tmp_path, old, new, key, expected):
    path = write(tmp_path, MINIMAL.replace(old, new, 1))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert str(path) in message
    assert f"key '{key}'" in message
    assert expected in message
    assert info.value.key == key


def test_invalid_toml_is_reported_with_the_file(tmp_path):
    path = write(tmp_path, "[scene\ntargets = 1")
    with pytest.raises(SceneError, match="valid TOML"):
        load_scene(path)


def test_missing_scene_table(tmp_path):
    with pytest.raises(SceneError, match="key 'scene'"):
        load_scene(
            write(tmp_path, MINIMAL.replace("[scene]", "[robot]").replace('targets = ["mug"]', ""))
        )


@pytest.mark.parametrize("name", ["shelf", "box"])
def test_round_trip_through_toml(tmp_path, name):
    scene = load_scene(name)
    again = load_scene(write(tmp_path, scene_to_toml(scene), f"{name}.toml"))
    assert again.targets == scene.targets
    assert [o.kind for o in again.objects] == [o.kind for o in scene.objects]
    for a, b in zip(again.objects, scene.objects, strict=True):
        assert a.T_world_object == pytest.approx(b.T_world_object, abs=1e-5)
    assert [f.boards for f in again.fixtures] == [f.boards for f in scene.fixtures]
    assert again.robot.homes == scene.robot.homes


HOMES = """
[robot]
position = [0, 0, 0]

[robot.homes]
ur5e_2f85 = [0.0, -1.9, 2.2, -1.9, -1.57, 0.0]
"""


def test_a_scene_may_give_another_robot_its_home(tmp_path):
    scene = load_scene(write(tmp_path, MINIMAL + HOMES))
    assert scene.robot.home_of("ur5e_2f85") == (0.0, -1.9, 2.2, -1.9, -1.57, 0.0)
    assert scene.robot.home_of("panda") is None  # the Panda's is `home`
    assert load_scene("shelf").robot.home_of("ur5e_2f85") is not None


def test_a_robot_home_that_is_not_a_list_of_numbers_is_named(tmp_path):
    path = write(tmp_path, MINIMAL + HOMES.replace("[0.0, -1.9", '["a", -1.9'))
    with pytest.raises(SceneError, match=re.escape("robot.homes.ur5e_2f85")):
        load_scene(path)


def test_describe_scene_lists_what_is_there():
    from gracelang.scenes import describe_scene

    text = describe_scene(load_scene("diner"))
    assert "scene diner (builtin:diner)" in text
    assert "2 bowl" in text and "2 fork" in text
    assert "targets: spatula, pan, fork_1" in text
