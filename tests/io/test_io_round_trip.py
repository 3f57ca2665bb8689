"""200 random rigid grasps through every format: same order, same poses (1e-9), same ranking
under a hierarchy; the format is guessed from the file; writes are atomic."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gracelang
from gracelang.context import Context
from gracelang.criteria.registry import Registry
from gracelang.io import (
    FORMATS,
    GraspFormatError,
    GraspSet,
    guess_format,
    read_grasps,
    write_grasps,
)

FILES = {
    "matrix": ("m.npz", "m.npy", "m.json"),
    "gracelang": ("g.npz",),
    "contact-graspnet": ("c.npz",),
    "graspnet": ("n.npy",),
    "acronym": ("a.h5", "a.hdf5"),
    "acronym-json": ("a.json",),
    "graspgen-json": ("gg.json",),
    "graspgen": ("g.yaml", "g.yml"),
    "csv": ("p.csv",),
}
HELD = {  # the per-grasp fields each format holds besides the pose
    "matrix": {"scores", "widths"},
    "gracelang": {"scores"},
    "contact-graspnet": {"scores", "widths"},
    "graspnet": {"scores", "widths"},
    "acronym": {"scores"},
    "acronym-json": {"scores"},
    "graspgen-json": {"scores"},
    "graspgen": {"scores"},
    "csv": {"scores", "widths"},
}
RANKING = """
criterion high = test.height(height = 10 cm, sharpness = 50)
criterion down = test.upright()
priority 1: down
priority 2: high
"""


def test_every_format_is_tested() -> None:
    assert set(FILES) == set(FORMATS) == set(HELD)


@pytest.mark.parametrize("fmt, name", [(f, n) for f, names in FILES.items() for n in names])
def test_random_grasps_round_trip_in_order(
    tmp_path: Path, random_grasps, camera: np.ndarray, fmt: str, name: str, test_registry: Registry
) -> None:  # type: ignore[no-untyped-def]
    T, scores, widths = random_grasps
    cam = {"T_world_cam": camera} if FORMATS[fmt].camera_frame else {}
    path = write_grasps(tmp_path / name, GraspSet(T, scores, widths), fmt, **cam)
    assert guess_format(path).name == fmt
    back = read_grasps(path, trusted=True, **cam)
    np.testing.assert_allclose(back.T_world_grasp, T, rtol=0, atol=1e-9)
    held = HELD[fmt] if not name.endswith(".npy") or fmt != "matrix" else set()
    for field, given in (("scores", scores), ("widths", widths)):
        if field in held:
            np.testing.assert_allclose(getattr(back, field), given, rtol=0, atol=1e-9)
    hierarchy = gracelang.compile_source(RANKING, registry=test_registry)
    u_given = hierarchy.utility(T, Context()).numpy()
    u_back = hierarchy.utility(back.T_world_grasp, Context()).numpy()
    assert (
        np.argsort(-u_given, kind="stable").tolist() == np.argsort(-u_back, kind="stable").tolist()
    )


def test_graspnet_round_trip_keeps_depth_height_and_object(tmp_path: Path, random_grasps) -> None:  # type: ignore[no-untyped-def]
    T, scores, widths = random_grasps
    rows = np.zeros((len(T), 17))
    rows[:, :4] = np.stack([scores, widths, np.full(200, 0.02), np.linspace(0.01, 0.04, 200)], 1)
    rows[:, 4:13] = T[:, :3, :3].reshape(-1, 9)
    rows[:, 13:16] = T[:, :3, 3]
    rows[:, 16] = np.arange(200) % 7
    np.save(tmp_path / "in.npy", rows)
    grasps = read_grasps(tmp_path / "in.npy")
    write_grasps(tmp_path / "out.npy", grasps, "graspnet")
    np.testing.assert_allclose(np.load(tmp_path / "out.npy"), rows, rtol=0, atol=1e-12)


def test_order_and_extra_columns_follow_take(random_grasps) -> None:  # type: ignore[no-untyped-def]
    T, scores, widths = random_grasps
    grasps = GraspSet(T, scores, widths, extra={"depth": np.arange(200.0)})
    order = np.argsort(-scores)
    picked = grasps.take(order)
    assert picked.extra["depth"].tolist() == order.astype(float).tolist()
    assert (picked.scores == scores[order]).all()


def test_float32_files_are_projected_onto_rotations(tmp_path: Path, random_grasps) -> None:  # type: ignore[no-untyped-def]
    T = random_grasps[0]
    np.save(tmp_path / "f32.npy", T.astype(np.float32))
    back = read_grasps(tmp_path / "f32.npy").T_world_grasp
    R = back[:, :3, :3]
    np.testing.assert_allclose(R.transpose(0, 2, 1) @ R, np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)  # fmt: skip
    np.testing.assert_allclose(back, T, atol=1e-6)


def test_a_failed_write_leaves_the_old_file(tmp_path: Path, random_grasps, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    T = random_grasps[0]
    path = write_grasps(tmp_path / "g.npy", T[:3])

    def broken(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise OSError("disk full")

    monkeypatch.setattr(np, "save", broken)
    with pytest.raises(OSError, match="disk full"):
        write_grasps(path, T)
    assert np.load(path).shape == (3, 4, 4)
    assert [p.name for p in tmp_path.iterdir()] == ["g.npy"]  # no temporary left behind


def test_writing_checks_the_grasps(tmp_path: Path, random_grasps) -> None:  # type: ignore[no-untyped-def]
    T = random_grasps[0].copy()
    T[5, :3, :3] *= 2.0
    with pytest.raises(GraspFormatError, match="the grasps to write: grasp 5 is not a rotation"):
        write_grasps(tmp_path / "g.npy", T)
    assert not (tmp_path / "g.npy").exists()
