"""Mesh and URDF objects in scene files: keys, paths, parts and the checks of the mesh file."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

from gracelang.scenes import SceneError, load_scene
from gracelang.scenes.mesh_shapes import GENERATORS, lying_indices, make_shape, write_shape_scene
from gracelang.scenes.meshes import MeshFileError, MeshWarning

SCENE = """[scene]
targets = ["thing"]
[[object]]
name = "thing"
position = [0.5, 0, 0]
{keys}
"""


def _scene(tmp_path: Path, keys: str, mesh: trimesh.Trimesh | None = None, name="m.obj"):
    if mesh is not None:
        mesh.export(tmp_path / name)
    path = tmp_path / "s.toml"
    path.write_text(SCENE.format(keys=keys))
    return path


def test_mesh_object_is_read_relative_to_the_scene_file(tmp_path):
    shape = make_shape(6, 0)  # the mug: handle and rim boxes
    scene = load_scene(write_shape_scene(shape, tmp_path / "sub"))
    spec = scene.object("target")
    assert spec.source is not None and Path(spec.source.path) == tmp_path / "sub" / "mug.obj"
    assert spec.kind == "mug"
    assert [p.name for p in spec.source.parts] == ["handle", "rim"]
    assert spec.source.labelled


def test_millimetres_are_refused_with_the_fix(tmp_path):
    mesh = trimesh.creation.box([40.0, 30.0, 50.0])  # a 4 cm box written in millimetres
    with pytest.raises(MeshFileError, match=r"m\.obj.*looks like millimetres; set scale = 0\.001"):
        load_scene(_scene(tmp_path, 'mesh = "m.obj"', mesh))
    spec = load_scene(_scene(tmp_path, 'mesh = "m.obj"\nscale = 0.001', mesh)).objects[0]
    assert spec.source is not None and spec.source.scale == 0.001


def test_tiny_huge_and_flat_meshes_are_errors(tmp_path):
    tiny = trimesh.creation.box([0.001, 0.001, 0.001])
    with pytest.raises(MeshFileError, match="smaller than 5 mm"):
        load_scene(_scene(tmp_path, 'mesh = "m.obj"', tiny))
    huge = trimesh.creation.icosphere(7, radius=0.03)  # 327,680 faces
    with pytest.raises(MeshFileError, match=r"more than 200000.*simplify"):
        load_scene(_scene(tmp_path, 'mesh = "huge.ply"', huge, "huge.ply"))
    flat = trimesh.Trimesh([[0, 0, 0], [0.05, 0, 0], [0, 0.05, 0]], [[0, 1, 2]])
    with pytest.raises(MeshFileError, match="degenerate"):
        load_scene(_scene(tmp_path, 'mesh = "flat.stl"', flat, "flat.stl"))


def test_an_open_mesh_warns_naming_the_file(tmp_path):
    mesh = trimesh.creation.box([0.04, 0.04, 0.04])
    mesh.update_faces(np.arange(len(mesh.faces)) > 1)  # remove one side
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_scene(_scene(tmp_path, 'mesh = "open.obj"', mesh, "open.obj"))
    messages = [str(w.message) for w in caught if issubclass(w.category, MeshWarning)]
    assert messages and "open.obj" in messages[0] and "not watertight" in messages[0]


@pytest.mark.parametrize(
    ("keys", "match"),
    [
        ('mesh = "missing.obj"', r"object\[0\]\.mesh.*an existing file"),
        ('mesh = "m.xyz"', r"object\[0\]\.mesh.*a file ending in \.obj"),
        ('mesh = "m.obj"\nurdf = "t.urdf"', "either 'mesh' or 'urdf'"),
        ('mesh = "m.obj"\nparams = { radius = 1 }', "one of the keys"),
        ('mesh = "m.obj"\n[[object.part]]\nname = "handle"', "exactly one of 'box'"),
        ('mesh = "m.obj"\n[[object.part]]\nname = "h"\nbox = [0, 0, 0, 0, 1, 1]', "min < max"),
        ('mesh = "m.obj"\n[[object.part]]\nname = "h"\nsphere = [0, 0, 0, -1]', "positive radius"),
    ],
)
def test_bad_object_tables_name_the_key(tmp_path, keys, match):
    with pytest.raises(SceneError, match=match):
        load_scene(_scene(tmp_path, keys, trimesh.creation.box([0.04, 0.04, 0.04])))


def test_every_generated_shape_passes_the_checks():
    for index in range(len(GENERATORS)):
        shape = make_shape(index, 100 + index)
        assert shape.mesh.is_watertight, shape.name
        assert 0.005 < shape.mesh.extents.max() < 0.3, shape.name
        assert abs(shape.mesh.bounds[0, 2]) < 1e-9, shape.name


def test_the_lying_thin_shapes_are_thin_long_and_lie_along_x():
    for index in lying_indices()[1:]:  # the capsule (first) may be up to 5 cm thick
        for seed in range(10):
            shape = make_shape(index, seed)
            length, width, height = shape.mesh.extents
            assert 0.08 <= length <= 0.21, shape.name
            assert min(width, height) >= 0.015 and max(width, height) <= 0.041, shape.name
            assert shape.mesh.is_watertight, shape.name


def test_a_mesh_scene_survives_the_writer(tmp_path):
    from gracelang.scenes.writer import scene_to_toml

    scene = load_scene(write_shape_scene(make_shape(6, 0), tmp_path))
    again = tmp_path / "again.toml"
    again.write_text(scene_to_toml(scene))
    spec, back = scene.object("target"), load_scene(again).object("target")
    assert back.source == spec.source and back.kind == spec.kind
    assert np.allclose(back.T_world_object, spec.T_world_object, atol=1e-6)
