"""Run trials serially, in local processes, or on a Ray cluster; retry a failure once.

Every executor feeds the same loop (`_drive`): keep up to `capacity` trials in flight, hand each
finished row to `on_row` at once (the caller appends it to the results file), and give a trial
that failed — its row says so, its task raised, or its worker died — one more attempt before it
is recorded as a failed row. No trial is ever dropped.

When a local worker process dies, the pool cannot say which trial killed it: the trials that
were in flight are "lost", not charged, and run again one at a time in a fresh pool, where a
death can only be the running trial's own (and then counts as its attempt).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import replace
from typing import Any, Protocol

from gracelang.errors import require_module
from gracelang.experiments.grid import TrialSpec
from gracelang.experiments.trial import FAILED, TrialRow, failed_row, prepare_worker, run_trial

MAX_ATTEMPTS = 2  # the first run and one retry
TaskFn = Callable[[TrialSpec, "str | None"], TrialRow]
OnRow = Callable[[TrialRow], None]
LOST = "lost with its worker process"  # the error of a trial whose pool died around it
Finished = tuple[Any, "TrialRow | None", "str | None"]  # (handle, row, error)


class _Backend(Protocol):
    capacity: int

    def submit(self, spec: TrialSpec) -> Any: ...

    def wait(self, handles: Sequence[Any]) -> list[Finished]: ...

    def close(self) -> None: ...


def _drive(specs: Sequence[TrialSpec], backend: _Backend, on_row: OnRow) -> None:
    queue = deque((spec, 1) for spec in specs)
    alone: deque[tuple[TrialSpec, int]] = deque()  # lost trials, to rerun one at a time
    in_flight: dict[Any, tuple[TrialSpec, int]] = {}
    try:
        while queue or alone or in_flight:
            if alone and not in_flight:
                spec, attempt = alone.popleft()
                in_flight[backend.submit(spec)] = (spec, attempt)
            while queue and not alone and len(in_flight) < backend.capacity:
                spec, attempt = queue.popleft()
                in_flight[backend.submit(spec)] = (spec, attempt)
            isolated = len(in_flight) == 1
            for handle, row, error in backend.wait(list(in_flight)):
                spec, attempt = in_flight.pop(handle)
                if row is not None and row.status == FAILED:
                    error = row.error
                if error == LOST and not isolated:
                    alone.append((spec, attempt))  # not its fault, as far as we know
                elif error is None and row is not None:
                    on_row(replace(row, attempts=attempt))
                elif attempt < MAX_ATTEMPTS:
                    (alone if error == LOST else queue).appendleft((spec, attempt + 1))
                else:
                    last = row or failed_row(spec, error or "unknown failure")
                    on_row(replace(last, status=FAILED, error=error, attempts=attempt))
    finally:
        backend.close()


class _Serial:
    """In this process, one trial at a time (torch on one thread, as in the workers)."""

    capacity = 1

    def __init__(self, task: TaskFn, out: str | None) -> None:
        self.task, self.out = task, out
        self._done: dict[int, Finished] = {}
        self._count = 0

    def submit(self, spec: TrialSpec) -> int:
        self._count += 1
        try:
            self._done[self._count] = (self._count, self.task(spec, self.out), None)
        except Exception as e:
            self._done[self._count] = (self._count, None, f"{type(e).__name__}: {e}")
        return self._count

    def wait(self, handles: Sequence[Any]) -> list[Finished]:
        return [self._done.pop(h) for h in handles]

    def close(self) -> None:
        pass


class _Processes:
    """A spawn-started process pool (fork and torch/PyBullet threads do not mix)."""

    def __init__(self, task: TaskFn, out: str | None, workers: int) -> None:
        self.task, self.out, self.capacity = task, out, workers
        self._pool = self._new_pool()

    def _new_pool(self) -> ProcessPoolExecutor:
        context = multiprocessing.get_context("spawn")
        return ProcessPoolExecutor(self.capacity, mp_context=context, initializer=prepare_worker)

    def submit(self, spec: TrialSpec) -> Future:
        return self._pool.submit(self.task, spec, self.out)

    def wait(self, handles: Sequence[Any]) -> list[Finished]:
        done, _ = wait(handles, return_when=FIRST_COMPLETED)
        finished = [self._result(f) for f in done]
        if any(isinstance(f.exception(), BrokenProcessPool) for f in done):
            # every trial in flight is lost with the pool; they rerun in a new one
            wait(handles)
            finished = [self._result(f) for f in handles]
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = self._new_pool()
        return finished

    @staticmethod
    def _result(future: Future) -> Finished:
        error = future.exception()
        if error is None:
            return future, future.result(), None
        if isinstance(error, BrokenProcessPool):
            return future, None, LOST
        return future, None, f"{type(error).__name__}: {error}"

    def close(self) -> None:
        self._pool.shutdown(wait=True, cancel_futures=True)


def _ray_entry(task: TaskFn, spec: TrialSpec, out: str | None) -> TrialRow:
    prepare_worker()
    return task(spec, out)


class _Ray:
    """Tasks on a Ray cluster (`address`), or on a local instance started here (`"local"`)."""

    def __init__(self, task: TaskFn, out: str | None, address: str, workers: int | None) -> None:
        self.ray = import_ray()
        self._started = not self.ray.is_initialized()
        if self._started and address == "local":
            # Ray nices its workers to 15; on a shared machine they would then barely run
            os.environ.setdefault("RAY_worker_niceness", "0")
        if self._started:
            self.ray.init(**ray_init_args(address, workers))
        cpus = int(self.ray.cluster_resources().get("CPU", 1))
        self.capacity = 2 * max(1, workers or cpus)  # a little queue keeps every CPU busy
        self._remote = self.ray.remote(num_cpus=1, max_retries=0)(_ray_entry)
        self.task, self.out = task, out

    def submit(self, spec: TrialSpec) -> Any:
        return self._remote.remote(self.task, spec, self.out)

    def wait(self, handles: Sequence[Any]) -> list[Finished]:
        ready, _ = self.ray.wait(list(handles), num_returns=1)
        finished: list[Finished] = []
        for ref in ready:
            try:
                finished.append((ref, self.ray.get(ref), None))
            except Exception as e:  # RayTaskError, WorkerCrashedError, ...
                finished.append((ref, None, f"{type(e).__name__}: {e}"))
        return finished

    def close(self) -> None:
        if self._started:
            self.ray.shutdown()


def import_ray() -> Any:
    """The ray module, or an error that says how to install it."""
    return require_module("ray", "ray", "'gracelang[ray]'", "Ray is not installed")


def ray_init_args(address: str, workers: int | None) -> dict[str, Any]:
    """`ray.init` arguments; a local instance imports this very gracelang in its workers."""
    if address != "local":
        return {"address": address, "log_to_driver": False}
    from gracelang.experiments.hierarchies import PACKAGE_ROOT

    path = os.pathsep.join(p for p in (str(PACKAGE_ROOT), os.environ.get("PYTHONPATH")) if p)
    return {
        "num_cpus": workers or os.cpu_count(),
        "include_dashboard": False,
        "log_to_driver": False,
        "runtime_env": {"env_vars": {"PYTHONPATH": path}},
    }


def execute(
    specs: Sequence[TrialSpec],
    on_row: OnRow,
    out: str | None = None,
    workers: int = 1,
    ray: str | None = None,
    task: TaskFn = run_trial,
) -> None:
    """Run `specs` and pass every finished row to `on_row` (in the order they finish).

    `ray` ("local" or a cluster address) wins over `workers`; with Ray, `workers` caps the CPUs
    of a local instance. `workers` = 1 runs in this process.
    """
    if not specs:
        return
    backend: _Backend
    if ray:
        backend = _Ray(task, out, ray, workers if workers > 1 else None)
    elif workers > 1:
        backend = _Processes(task, out, min(workers, len(specs)))
    else:
        backend = _Serial(task, out)
    with _one_thread() if backend.capacity == 1 and not ray else contextlib.nullcontext():
        _drive(specs, backend, on_row)


@contextlib.contextmanager
def _one_thread() -> Iterator[None]:
    """One torch thread while trials run here, as in a worker; the caller's setting after."""
    import torch

    threads = torch.get_num_threads()
    prepare_worker()
    try:
        yield
    finally:
        torch.set_num_threads(threads)
