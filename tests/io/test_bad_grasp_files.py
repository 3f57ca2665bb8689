"""Golden errors: a bad file of each format gets a GraspFormatError naming the file, the key or
line, and what was expected (FILE stands for the file's path)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np
import pytest

from gracelang.errors import GraceError
from gracelang.io import GraspFormatError, read_grasps

EYES = np.eye(4)[None].repeat(5, axis=0)  # five valid grasps
ROTATION = "expected RᵀR = I and det R = 1 within 1e-05"
CSV_HEADER = "expected a header naming x,y,z,qw,qx,qy,qz (any order) and optionally score,width"
ISAAC = "expected confidence, position [x, y, z], orientation {w, xyz: [x, y, z]}"
CAMERA = {"trusted": True, "T_world_cam": np.eye(4)}


def _changed(index: tuple, value: float) -> np.ndarray:
    T = EYES.copy()
    T[index] = value
    return T


def _graspnet(index: tuple, value: float) -> np.ndarray:
    rows = np.zeros((3, 17))
    rows[:, 4:13] = np.eye(3).ravel()
    rows[index] = value
    return rows


def _h5(**datasets: object) -> Callable[[Path], None]:
    def make(path: Path) -> None:
        with h5py.File(path, "w") as f:
            for key, value in datasets.items():
                f[key.replace("__", "/")] = value

    return make


def _text(text: str) -> Callable[[Path], None]:
    return lambda path: path.write_text(text)


def _isaac(entries: str) -> Callable[[Path], None]:
    return _text(f"format: isaac_grasp\nformat_version: 1.0\ngrasps:\n{entries}")


def _scaled(path: Path) -> None:
    T = EYES.copy()
    T[3, :3, :3] *= 1.2
    np.save(path, T)


CASES = [
    # matrix / any .npy
    (
        "scaled.npy",
        _scaled,
        {},
        f"FILE: array: grasp 3 is not a rotation (off by 0.44); {ROTATION}",
    ),
    (
        "nan.npy",
        lambda p: np.save(p, _changed((2, 0, 3), np.nan)),
        {},
        "FILE: array: grasp 2 is not finite (NaN or inf); expected finite numbers",
    ),
    (
        "bottom.npy",
        lambda p: np.save(p, _changed((1, 3, 0), 1.0)),
        {},
        "FILE: array: grasp 1 has a last row other than [0 0 0 1]; expected homogeneous transforms",
    ),
    (
        "rotations.npy",
        lambda p: np.save(p, np.zeros((5, 3, 3))),
        {},
        "FILE: not a grasp file of a known format (shape (5, 3, 3)); "
        "expected one of graspnet, matrix",
    ),
    ("text.npy", _text("hello"), {}, "FILE: not an .npy array; expected numpy's save format"),
    (
        "objects.npy",
        lambda p: np.save(p, np.array([{}], dtype=object)),
        {},
        "FILE: an array of Python objects (a pickle); expected a numeric array",
    ),
    (
        "keys.npz",
        lambda p: np.savez(p, a=np.zeros(3), b=np.zeros(2)),
        {},
        "FILE: not a grasp file of a known format (keys a, b); expected one of gracelang, "
        "contact-graspnet, matrix",
    ),
    ("text.npz", _text("hello"), {}, "FILE: not an .npz archive; expected numpy's savez format"),
    (
        "scores.npz",
        lambda p: np.savez(p, transforms=EYES, scores=np.zeros(4)),
        {},
        "FILE: key 'scores': shape (4,); expected (5,), one per grasp",
    ),
    # graspnet
    (
        "nan_row.npy",
        lambda p: np.save(p, _graspnet((1, 14), np.nan)),
        {},
        "FILE: grasp 1 is not finite (NaN or inf); expected finite numbers",
    ),
    (
        "rotation.npy",
        lambda p: np.save(p, _graspnet((2, 4), 0.5)),
        {},
        f"FILE: columns 4..12 (rotation): grasp 2 is not a rotation (off by 0.75); {ROTATION}",
    ),
    (
        "sixteen.npy",
        lambda p: np.save(p, np.zeros((3, 16))),
        {"format": "graspnet"},
        "FILE: an array of shape (3, 16) (float64); expected (N, 17) GraspGroup rows",
    ),
    # Contact-GraspNet
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES}, scores={-1: np.ones(5)}),
        {},
        "FILE: a contact-graspnet file stores its arrays as Python pickles, and loading a pickle "
        "runs code from the file; pass trusted=True (gracec: --trusted) only for a file you trust",
    ),
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES}, scores={-1: np.ones(5)}),
        {"trusted": True},
        "FILE: contact-graspnet poses are in the camera frame; expected the "
        "camera's pose T_world_cam (gracec: --camera-pose FILE, a 4×4 matrix)",
    ),
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES}),
        CAMERA,
        "FILE: no key 'scores' (keys: pred_grasps_cam); expected Contact-GraspNet's "
        "pred_grasps_cam, scores, contact_pts",
    ),
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES, 2: EYES}, scores={-1: np.ones(5)}),
        CAMERA,
        "FILE: key 'scores': segments [-1]; expected the segments of 'pred_grasps_cam': [-1, 2]",
    ),
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES[:, :3]}, scores={-1: np.ones(5)}),
        CAMERA,
        "FILE: key 'pred_grasps_cam': segment -1: an array of shape (5, 3, 4) (float64); "
        "expected (n, 4, 4)",
    ),
    (
        "cgn.npz",
        lambda p: np.savez(p, pred_grasps_cam={-1: EYES}, scores={-1: np.ones(5)}),
        {"trusted": True, "T_world_cam": np.eye(3)},
        "FILE: T_world_cam: a camera pose of shape (3, 3); expected a 4×4 rigid transform",
    ),
    # ACRONYM HDF5 and JSON, GraspGen JSON
    (
        "no_grasps.h5",
        _h5(object__file="x.obj"),
        {},
        "FILE: no dataset 'grasps/transforms' (groups: object); expected ACRONYM's layout",
    ),
    ("text.h5", _text("hello"), {}, "FILE: not an HDF5 file; expected ACRONYM's .h5 layout"),
    (
        "short.h5",
        _h5(grasps__transforms=EYES, grasps__qualities__flex__object_in_gripper=np.ones(3)),
        {},
        "FILE: key 'grasps/qualities/flex/object_in_gripper': shape (3,); expected (5,), one per "
        "grasp",
    ),
    (
        "ragged.json",
        _text('{"transforms": [[[1, 0, 0, 0], [0, 1, 0]]], "object": "x"}'),
        {},
        "FILE: key 'transforms': not an array of numbers; expected (N, 4, 4) transforms",
    ),
    (
        "syntax.json",
        _text('{"transforms": [1,\n 2,,]}'),
        {},
        "FILE: line 2: not JSON (Expecting value)",
    ),
    (
        "graspgen.json",
        _text('{"object": {"file": "x"}, "grasps": {"transform": []}}'),
        {},
        "FILE: not a grasp file of a known format (keys grasps, object); expected one of "
        "acronym-json, graspgen-json, matrix",
    ),
    ("poses.json", _text('{"poses": []}'), {}, "FILE: no key 'transforms' (keys: poses)"),
    (
        "string.json",
        _text('"hello"'),
        {},
        "FILE: a JSON str; expected an object or a list of 4×4 matrices",
    ),
    # GraspGen isaac_grasp YAML
    (
        "other.yaml",
        _text("format: other\ngrasps: {}\n"),
        {},
        "FILE: key 'format': format 'other'; expected 'isaac_grasp'",
    ),
    (
        "entry.yaml",
        _isaac("  grasp_0: {position: [0, 0, 0]}\n"),
        {},
        f"FILE: key 'grasps/grasp_0': no orientation; {ISAAC}",
    ),
    (
        "norm.yaml",
        _isaac("  grasp_0: {position: [0, 0, 0], orientation: {w: 2, xyz: [0, 0, 0]}}\n"),
        {},
        "FILE: key 'grasps/grasp_0': an orientation of norm 2; expected a unit quaternion",
    ),
    (
        "position.yaml",
        _isaac("  grasp_0: {position: [0, 0], orientation: {w: 1, xyz: [0, 0, 0]}}\n"),
        {},
        "FILE: key 'grasps/grasp_0': position of 2 and xyz of 3 numbers; expected 3 each",
    ),
    (
        "confidence.yaml",
        _isaac(
            "  grasp_0: {confidence: 1, position: [0, 0, 0], orientation: {w: 1, xyz: [0, 0, 0]}}\n"
            "  grasp_1: {position: [0, 0, 0], orientation: {w: 1, xyz: [0, 0, 0]}}\n"
        ),
        {},
        "FILE: key 'grasps/grasp_1': no confidence; "
        "expected a confidence for every grasp or for none",
    ),
    (
        "syntax.yaml",
        _isaac("  grasp_0: [\n  x: y: z\n"),
        {},
        "FILE: line 5: not YAML (did not find expected ',' or ']')",
    ),
    # CSV
    (
        "no_header.csv",
        _text("0.5,0.1,0.1,1,0,0,0\n"),
        {},
        "FILE: line 1: header '0.5,0.1,0.1,1,0,0,0': missing x, y, z, qw, qx, qy, qz; "
        + CSV_HEADER,
    ),
    (
        "unknown.csv",
        _text("x,y,z,qw,qx,qy,qz,foo\n"),
        {},
        f"FILE: line 1: header 'x,y,z,qw,qx,qy,qz,foo': unknown foo; {CSV_HEADER}",
    ),
    (
        "word.csv",
        _text("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,0,zero,1,0,0,0\n"),
        {},
        "FILE: line 3: '0,0,zero,1,0,0,0' is not numbers; expected 7 numbers",
    ),
    (
        "short.csv",
        _text("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,0,0,1,0,0\n"),
        {},
        "FILE: line 3: 6 values; expected 7, one per header name",
    ),
    (
        "norm.csv",
        _text("x,y,z,qw,qx,qy,qz\n0,0,0,1,0,0,0\n0,0,0,1,1,0,0\n"),
        {},
        "FILE: line 3: a quaternion of norm 1.41421; expected a unit quaternion (qw, qx, qy, qz)",
    ),
    (
        "nan.csv",
        _text("x,y,z,qw,qx,qy,qz\n0,0,nan,1,0,0,0\n"),
        {},
        "FILE: line 2: not finite (NaN or inf); expected finite numbers",
    ),
    # gracelang's grasps.npz, names and extensions
    (
        "grasps.npz",
        lambda p: np.savez(p, transforms=EYES),
        {"format": "gracelang"},
        "FILE: no key 'utility' (keys: transforms)",
    ),
    (
        "grasps.txt",
        _text("x"),
        {},
        "FILE: no grasp format has the extension '.txt'; expected one "
        "of .csv .h5 .hdf5 .json .npy .npz .yaml .yml, or name the format",
    ),
    (
        "grasps.npy",
        lambda p: np.save(p, EYES),
        {"format": "graspnett"},
        "FILE: unknown grasp format 'graspnett'; expected did you mean 'graspnet'? one of matrix, "
        "gracelang, contact-graspnet, graspnet, acronym, acronym-json, graspgen-json, graspgen, "
        "csv",
    ),
    ("missing.npy", lambda p: None, {}, "FILE: no such file"),
]


@pytest.mark.parametrize("name, make, options, message", CASES)
def test_bad_file_message(
    tmp_path: Path, name: str, make: Callable[[Path], None], options: dict, message: str
) -> None:
    path = tmp_path / name
    make(path)
    with pytest.raises(GraspFormatError) as caught:
        read_grasps(path, **options)
    assert str(caught.value).replace(str(path), "FILE") == message
    assert isinstance(caught.value, GraceError) and caught.value.path == str(path)
