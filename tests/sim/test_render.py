"""Rendering: a PNG of the scene, with grasp outlines coloured red (low) to blue (high)."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest

from gracelang.geometry.gripper import DEFAULT, gripper_model
from gracelang.scenes import SceneError
from gracelang.sim import reference_grasps, render_scene_png


def test_gripper_outline_matches_the_grasp_frame():
    segments = DEFAULT.outline()
    fingers = segments[2:]
    # the two fingers sit at ±x (closing axis) and extend along +z (approach) to the fingertips
    assert sorted(fingers[:, 0, 0]) == pytest.approx([-0.04, 0.04])
    assert fingers[:, 1, 2] == pytest.approx([0.1122, 0.1122], abs=2e-3)
    assert np.all(segments[:, :, 1] == 0)
    wide = gripper_model("ur5e_2f85").outline()  # the 2F-85: 8.6 cm open, its tips at 14.9 cm
    assert sorted(wide[2:, 0, 0]) == pytest.approx([-0.043, 0.043])
    assert wide[2:, 1, 2] == pytest.approx([0.1492, 0.1492], abs=1e-3)
    shut = gripper_model("ur5e_2f85").outline(0.01)  # closing, the tips move out along +z
    assert shut[2:, 1, 2] == pytest.approx([0.1632, 0.1632], abs=1e-3)


def test_render_with_grasps_draws_them(tmp_path, worlds):
    world = worlds("diner")
    G = reference_grasps("diner", "spatula", world.object_pose("spatula"))[0]
    grasps = np.stack([G, G.copy(), G.copy()])
    grasps[1, :3, 3] += [0.0, 0.05, 0.0]
    grasps[2, :3, 3] += [0.0, -0.05, 0.0]
    plain = render_scene_png(world, tmp_path / "plain.png")
    drawn = render_scene_png(world, tmp_path / "drawn.png", grasps, np.array([0.0, 0.5, 1.0]))
    a, b = mpimg.imread(plain), mpimg.imread(drawn)
    assert a.shape == b.shape and a.shape[0] > 500
    # red (low score) and blue (high score) pixels appear only where grasps were drawn
    red = (b[..., 0] > 0.6) & (b[..., 1] < 0.2) & (b[..., 2] < 0.25)
    blue = (b[..., 2] > 0.45) & (b[..., 0] < 0.3) & (b[..., 1] < 0.4)
    red_before = (a[..., 0] > 0.6) & (a[..., 1] < 0.2) & (a[..., 2] < 0.25)
    assert red.sum() > 50 + red_before.sum()
    assert blue.sum() > 50


def test_render_by_name_validates_the_scene(tmp_path):
    with pytest.raises(SceneError):
        render_scene_png("no_such_scene", tmp_path / "x.png")
    path = render_scene_png("bowl_knife", tmp_path / "bowl.png")
    assert path.exists() and path.stat().st_size > 10_000


def test_load_grasps_npz(tmp_path):
    from gracelang.sim import SimError, load_grasps_npz

    T = np.tile(np.eye(4), (3, 1, 1))
    np.savez(tmp_path / "g.npz", transforms=T, utility=np.array([-3.0, -2.0, -1.0]))
    grasps, scores = load_grasps_npz(tmp_path / "g.npz")
    assert grasps.shape == (3, 4, 4) and scores.tolist() == [-3.0, -2.0, -1.0]
    np.savez(tmp_path / "bad.npz", poses=T)
    with pytest.raises(SimError, match="transforms"):
        load_grasps_npz(tmp_path / "bad.npz")


def test_scene_command_validates_checks_and_renders(tmp_path):
    from gracelang.runner.scene import scene_command

    np.savez(tmp_path / "g.npz", transforms=np.tile(np.eye(4), (2, 1, 1)), utility=[0.0, 1.0])
    text = scene_command(
        "bowl_knife", png=tmp_path / "s.png", grasps=tmp_path / "g.npz", check=True
    )
    assert "scene bowl_knife" in text and "simulation check with panda: ok" in text
    assert "with 2 grasps" in text and (tmp_path / "s.png").exists()
    with pytest.raises(SceneError):
        scene_command(tmp_path / "missing.toml")
