"""One grasp of a cube written BY HAND in each tool's documented convention reads back as the
same hand pose (conftest.CUBE_GRASP), and our writer then reader returns what it was given.

The files are made here with the tools' own layout (h5py, np.savez of dicts, literal YAML, JSON
and CSV text), from each tool's convention as its code states it, never with our writers.
"""

from __future__ import annotations

import json
from pathlib import Path

import h5py
import numpy as np
import pytest
from io_testkit import CUBE_GRASP

from gracelang.io import read_grasps, write_grasps

TOL = 1e-9


def _assert_cube(grasps, n: int = 1) -> None:  # type: ignore[no-untyped-def]
    assert grasps.T_world_grasp.shape == (n, 4, 4)
    np.testing.assert_allclose(grasps.T_world_grasp[0], CUBE_GRASP, rtol=0, atol=TOL)


def test_acronym_h5(tmp_path: Path) -> None:
    # ACRONYM's frame is ours: the transform is the hand pose in the (scaled) mesh frame.
    path = tmp_path / "Cube_0.05.h5"
    with h5py.File(path, "w") as f:
        f["grasps/transforms"] = CUBE_GRASP[None]
        f["grasps/qualities/flex/object_in_gripper"] = np.array([1])
        f["object/file"] = "meshes/Cube/abc.obj"
        f["object/scale"] = 0.05
    grasps = read_grasps(path)
    _assert_cube(grasps)
    assert grasps.scores.tolist() == [1.0]
    assert grasps.meta["object_file"] == "meshes/Cube/abc.obj"
    assert grasps.meta["object_scale"] == 0.05


def test_acronym_json(tmp_path: Path) -> None:
    path = tmp_path / "cube.json"
    path.write_text(
        '{"object": "meshes/Cube/abc.obj", "object_scale": 0.05,'
        ' "transforms": [[[1, 0, 0, 0.5], [0, -1, 0, 0.1], [0, 0, -1, 0.1284], [0, 0, 0, 1]]],'
        ' "quality_flex_object_in_gripper": [1]}'
    )
    grasps = read_grasps(path)
    assert grasps.meta["format"] == "acronym-json"
    _assert_cube(grasps)


def test_graspgen_json(tmp_path: Path) -> None:
    path = tmp_path / "cube.json"
    path.write_text(
        '{"object": {"file": "cube.obj", "scale": 1.0}, "grasps": {"transforms":'
        " [[[1, 0, 0, 0.5], [0, -1, 0, 0.1], [0, 0, -1, 0.1284], [0, 0, 0, 1]]],"
        ' "object_in_gripper": [true]}}'
    )
    grasps = read_grasps(path)
    assert grasps.meta["format"] == "graspgen-json"
    _assert_cube(grasps)
    assert grasps.scores.tolist() == [1.0]


def test_graspgen_isaac_yaml_orders_by_number(tmp_path: Path) -> None:
    # R = diag(1, -1, -1) is a half turn about x: q = (w 0, xyz 1 0 0). The names are written
    # sorted as strings, as yaml.dump does: grasp_10 comes before grasp_2.
    path = tmp_path / "cube.yaml"
    path.write_text(
        "format: isaac_grasp\nformat_version: 1.0\ngrasps:\n"
        "  grasp_0:\n    confidence: 0.9\n    position: [0.5, 0.1, 0.1284]\n"
        "    orientation: {w: 0.0, xyz: [1.0, 0.0, 0.0]}\n"
        "  grasp_10:\n    confidence: 0.1\n    position: [0.0, 0.0, 1.0]\n"
        "    orientation: {w: 1.0, xyz: [0.0, 0.0, 0.0]}\n"
        "  grasp_2:\n    confidence: 0.5\n    position: [0.0, 0.0, 0.5]\n"
        "    orientation: {w: 1.0, xyz: [0.0, 0.0, 0.0]}\n"
    )
    grasps = read_grasps(path)
    _assert_cube(grasps, 3)
    assert grasps.scores.tolist() == [0.9, 0.5, 0.1]
    assert grasps.T_world_grasp[1:, 2, 3].tolist() == [0.5, 1.0]
    assert grasps.meta["names"] == ["grasp_0", "grasp_2", "grasp_10"]


def test_contact_graspnet_in_the_camera_frame(tmp_path: Path, camera: np.ndarray) -> None:
    # build_6d_grasp: R = [b, a × b, a], t = c + (w/2) b - 0.1034 a. Seen from the camera above
    # (conftest.T_WORLD_CAM) the grasp has b = x_cam, a = z_cam, so R = I; the cube's centre is
    # at (0.1, -0.1, 0.775) in the camera, a finger's contact 2.5 cm from it along -b.
    b, a, width = np.array([1.0, 0, 0]), np.array([0, 0, 1.0]), 0.05
    contact = np.array([0.075, -0.1, 0.775])
    G = np.eye(4)
    G[:3, :3] = np.stack([b, np.cross(a, b), a], axis=1)
    G[:3, 3] = contact + width / 2 * b - 0.1034 * a
    path = tmp_path / "predictions_cube.npz"
    np.savez(path, pred_grasps_cam={-1: G[None]}, scores={-1: np.array([0.7])},
             contact_pts={-1: contact[None]})  # fmt: skip
    grasps = read_grasps(path, trusted=True, T_world_cam=camera)
    _assert_cube(grasps)
    np.testing.assert_allclose(grasps.widths, [width], atol=TOL)
    assert grasps.scores.tolist() == [0.7]


def test_graspnet_row(tmp_path: Path) -> None:
    # graspnet: approach x_gn = -z_world, fingers along y_gn = +x_world, z_gn = x × y = -y_world;
    # its fingertips reach `depth` = 2 cm past t, and ours are at 0.1284 - 0.1122 = 0.0162, so
    # t_gn = (0.5, 0.1, 0.0362). Row: score, width, height, depth, R row-major, t, object id.
    row = [0.9, 0.05, 0.02, 0.02, 0, 1, 0, 0, 0, -1, -1, 0, 0, 0.5, 0.1, 0.0362, 3]
    path = tmp_path / "cube_graspnet.npy"
    np.save(path, np.array([row], dtype=np.float64))
    grasps = read_grasps(path)
    assert grasps.meta["format"] == "graspnet"
    _assert_cube(grasps)
    assert grasps.widths.tolist() == [0.05] and grasps.scores.tolist() == [0.9]
    assert grasps.extra["object_id"].tolist() == [3.0]


@pytest.mark.parametrize(
    "name, text",
    [
        ("cube.csv", "x,y,z,qw,qx,qy,qz\n0.5,0.1,0.1284,0,1,0,0\n"),
        ("scalar_last.csv", "x,y,z,qx,qy,qz,qw,score\n0.5,0.1,0.1284,1,0,0,0,0.5\n"),
        ("cube.json", "[[[1,0,0,0.5],[0,-1,0,0.1],[0,0,-1,0.1284],[0,0,0,1]]]"),
    ],
)
def test_text_formats(tmp_path: Path, name: str, text: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    _assert_cube(read_grasps(path))


def test_matrix_npy_and_gracelang_npz(tmp_path: Path) -> None:
    np.save(tmp_path / "one.npy", CUBE_GRASP)  # a single (4, 4) reads as one grasp
    _assert_cube(read_grasps(tmp_path / "one.npy"))
    np.savez_compressed(tmp_path / "grasps.npz", transforms=CUBE_GRASP[None],
                        utility=np.array([-1.5]), expected_rank=np.array([1.5]),
                        level_satisfied=np.array([1]), criteria=np.array(["stable"]),
                        p_stable=np.array([0.5]))  # fmt: skip
    grasps = read_grasps(tmp_path / "grasps.npz")
    assert grasps.meta["format"] == "gracelang" and grasps.meta["criteria"] == ["stable"]
    _assert_cube(grasps)
    assert grasps.scores.tolist() == [-1.5] and grasps.extra["p_stable"].tolist() == [0.5]


FORMATS_WITH_FILES = [
    ("matrix", "m.npz", {}),
    ("gracelang", "g.npz", {}),
    ("contact-graspnet", "c.npz", {"camera": True}),
    ("graspnet", "n.npy", {}),
    ("acronym", "a.h5", {}),
    ("acronym-json", "a.json", {}),
    ("graspgen-json", "gg.json", {}),
    ("graspgen", "g.yaml", {}),
    ("csv", "p.csv", {}),
]


@pytest.mark.parametrize("fmt, name, how", FORMATS_WITH_FILES)
def test_our_writer_then_reader_is_exact(
    tmp_path: Path, camera: np.ndarray, fmt: str, name: str, how: dict
) -> None:
    path = tmp_path / name
    cam = {"T_world_cam": camera} if how.get("camera") else {}
    from gracelang.io import GraspSet

    given = GraspSet(CUBE_GRASP[None].copy(), np.array([0.25]), np.array([0.05]))
    write_grasps(path, given, fmt, **cam)
    back = read_grasps(path, trusted=True, **cam)
    assert back.meta["format"] == fmt  # guessed from the file
    _assert_cube(back)
    assert back.scores is not None and abs(back.scores[0] - 0.25) < TOL
    if back.widths is not None:
        assert abs(back.widths[0] - 0.05) < TOL


def test_object_fields_round_trip(tmp_path: Path) -> None:
    from gracelang.io import GraspSet

    given = GraspSet(CUBE_GRASP[None].copy(), np.array([1.0]),
                     meta={"object_file": "mug.obj", "object_scale": 0.8})  # fmt: skip
    for name, fmt in (("a.h5", "acronym"), ("a.json", "acronym-json"), ("g.json", "graspgen-json")):
        back = read_grasps(write_grasps(tmp_path / name, given, fmt))
        assert back.meta["object_file"] == "mug.obj" and back.meta["object_scale"] == 0.8
    assert json.loads((tmp_path / "g.json").read_text())["object"] == {"file": "mug.obj",
                                                                      "scale": 0.8}  # fmt: skip
