"""Results file: appended row by row, read back by key, resumable after a crash mid-line."""

from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import pytest
from bench_tasks import ok_row, spec

from gracelang.experiments.store import ResultStore, write_grasps_csv
from gracelang.experiments.trial import FAILED


def test_rows_round_trip_and_resume_skips_recorded_keys(tmp_path: Path) -> None:
    store = ResultStore(tmp_path / "exp")
    a, b, c = ok_row(spec("a")), ok_row(spec("b"), successes=2), spec("c")
    store.append(a)
    store.append(b)
    rows = store.rows()
    assert rows[a.key] == a and rows[b.key] == b  # every field survives JSON
    assert rows[b.key].successes == 2 and rows[b.key].top1
    assert store.pending([a.key, c.key, b.key]) == [c.key]


def test_a_line_cut_short_is_skipped_and_the_next_append_starts_a_new_line(
    tmp_path: Path,
) -> None:
    store = ResultStore(tmp_path)
    store.append(ok_row(spec("a")))
    with store.path.open("a") as f:
        f.write(ok_row(spec("b")).to_json()[:40])  # the sweep died while writing
    with pytest.warns(UserWarning, match="unreadable row"):
        assert set(store.rows()) == {spec("a").key}
    store.append(ok_row(spec("c")))
    with pytest.warns(UserWarning):
        assert set(store.rows()) == {spec("a").key, spec("c").key}


def test_failed_rows_count_as_done_unless_retried_and_the_last_row_wins(tmp_path: Path) -> None:
    store = ResultStore(tmp_path)
    failed = replace(ok_row(spec("a")), status=FAILED, error="boom", grasps=())
    store.append(failed)
    assert store.pending([failed.key]) == []
    assert store.pending([failed.key], retry_failed=True) == [failed.key]
    store.append(ok_row(spec("a")))
    assert store.rows()[failed.key].status != FAILED


def test_grasps_csv_has_a_line_per_ranked_grasp(tmp_path: Path) -> None:
    rows = [ok_row(spec("a")), replace(ok_row(spec("b")), status=FAILED, error="x", grasps=())]
    path = write_grasps_csv(rows, tmp_path / "grasps.csv")
    lines = list(csv.DictReader(path.open()))
    assert len(lines) == rows[0].top + 1
    assert [line["success"] for line in lines[:2]] == ["True", "False"]
    assert lines[0]["firm"] == "False" and lines[0]["slip"] == "" and lines[-1]["firm"] == "False"
    assert lines[0]["p_clear"] == "0.9" and lines[-1]["category"] == FAILED
