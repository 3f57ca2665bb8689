"""The staged run folder: nothing is visible until it is published; a failure leaves nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from gracelang.artifacts import RunFolder


def test_files_appear_only_when_the_folder_is_published(tmp_path: Path) -> None:
    folder = RunFolder(tmp_path / "run")
    folder.path("a/grasps.npz").write_bytes(b"x")
    assert not (tmp_path / "run").exists()
    assert folder.published(folder.path("a/grasps.npz")) == str(tmp_path / "run/a/grasps.npz")
    assert folder.publish() == tmp_path / "run"
    assert (tmp_path / "run/a/grasps.npz").read_bytes() == b"x"
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # no staging folder left


def test_a_failure_inside_leaves_nothing_behind(tmp_path: Path) -> None:
    with pytest.raises(RuntimeError), RunFolder(tmp_path / "run") as folder:
        folder.path("grasps.npz").write_bytes(b"x")
        raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_publishing_replaces_a_folder_given_by_the_user(tmp_path: Path) -> None:
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "stale.txt").write_text("old run")
    folder = RunFolder(tmp_path / "out")
    folder.path("report.json").write_text("{}")
    folder.publish()
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["report.json"]
