"""Executors: every trial gives exactly one row; a failure is retried once, then recorded."""

from __future__ import annotations

from pathlib import Path

import pytest
from bench_tasks import spec, task

from gracelang.experiments.executors import MAX_ATTEMPTS, execute
from gracelang.experiments.trial import FAILED, OK, TrialRow


def run(specs, tmp_path: Path, workers: int = 1) -> dict[str, TrialRow]:
    rows: list[TrialRow] = []
    execute(specs, rows.append, str(tmp_path), workers=workers, task=task)
    assert sorted(r.key for r in rows) == sorted(s.key for s in specs)  # none lost, none twice
    return {r.target: r for r in rows}


def test_serial_retries_once_then_records_a_failed_row(tmp_path: Path) -> None:
    rows = run([spec("ok"), spec("raise"), spec("flaky"), spec("bad")], tmp_path)
    assert rows["ok"].status == OK and rows["ok"].attempts == 1
    assert rows["flaky"].status == OK and rows["flaky"].attempts == 2
    for name, message in (("raise", "task broke"), ("bad", "PyBullet went away")):
        assert rows[name].status == FAILED and rows[name].attempts == MAX_ATTEMPTS
        assert message in (rows[name].error or "")


def test_serial_restores_the_callers_torch_threads(tmp_path: Path) -> None:
    import torch

    before = torch.get_num_threads()
    run([spec("ok")], tmp_path)
    assert torch.get_num_threads() == before


def test_processes_survive_a_dying_worker(tmp_path: Path) -> None:
    specs = [spec("ok", 0), spec("crash"), spec("ok", 1), spec("flaky")]
    rows: list[TrialRow] = []
    execute(specs, rows.append, str(tmp_path), workers=2, task=task)
    assert sorted(r.key for r in rows) == sorted(s.key for s in specs)
    by_key = {r.key: r for r in rows}
    crash = by_key[spec("crash").key]
    assert crash.status == FAILED and crash.attempts == MAX_ATTEMPTS
    assert "worker process" in (crash.error or "")
    # trials in flight beside the crash are rerun alone and never charged for it
    for s, attempts in ((spec("ok", 0), 1), (spec("ok", 1), 1), (spec("flaky"), 2)):
        assert (by_key[s.key].status, by_key[s.key].attempts) == (OK, attempts)
    assert {r.worker.split(":")[-1] for r in rows if r.status == OK} - {""}


def test_ray_is_optional() -> None:
    from gracelang.errors import BackendUnavailableError
    from gracelang.experiments.executors import import_ray

    try:
        import ray
    except ImportError:
        with pytest.raises(BackendUnavailableError, match="gracelang\\[ray\\]"):
            import_ray()
    else:
        assert import_ray() is ray
