"""`gracec serve --workers N`: N worker processes, each a warm `GraspService` with its own
caches, behind the one listener of `http.py`.

A request goes to the worker that last served its context (the scene and target, or a
fingerprint of the cloud), so that its perception and criteria caches are reused, unless
another worker has fewer requests in hand; then to the least busy one. Routing changes only
the speed: a worker's answer depends on the request alone (`GraspService` starts every request
without what the criteria learnt from earlier ones), so the same request and seed give the
same grasps from any worker. Workers are started with `spawn` (no torch state is inherited),
run one request at a time, and leave when the front process goes. A worker that dies is
started again; the requests it held are answered with 500 `worker-crashed`, never dropped.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing as mp
import os
import queue
import signal
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

from gracelang.service.limits import Limits
from gracelang.service.replies import bad

START_TIMEOUT = 300.0  # [s] for a worker to import and report ready (a loaded machine is slow)
ANSWER_TIMEOUT = 900.0  # [s] the longest a request may wait for its worker
QUEUE_PER_WORKER = 8  # requests in hand per worker; beyond that for all of them: 503 busy
AFFINITY_KEYS = 256  # contexts remembered for routing
PARENT_CHECK = 1.0  # [s] how often an idle worker checks that the front process is there


@dataclass
class _Pending:
    worker: int
    done: threading.Event = field(default_factory=threading.Event)
    reply: tuple[int, dict[str, Any]] | None = None


@dataclass
class _Worker:
    index: int
    process: Any  # multiprocessing's SpawnProcess
    inbox: Any  # its multiprocessing Queue of (request id, body bytes, arrival)
    busy: int = 0
    served: int = 0
    restarts: int = 0
    contexts: int = 0

    @property
    def exitcode(self) -> int | None:
        return self.process.exitcode


class WorkerPool:
    """N worker processes serving `rules_dir` under `limits`; `answer` is thread-safe."""

    def __init__(self, rules_dir: str | Path, limits: Limits, count: int) -> None:
        self.rules_dir, self.limits = str(Path(rules_dir).resolve()), limits
        self._mp = mp.get_context("spawn")
        self._results = self._mp.Queue()
        self._lock = threading.Lock()
        self._pending: dict[int, _Pending] = {}
        self._affinity: OrderedDict[str, int] = OrderedDict()
        self._next_id = 0
        self._closing = False
        self.workers = [self._spawn(i) for i in range(count)]
        self._await_ready(count)
        threading.Thread(target=self._collect, daemon=True, name="pool-collect").start()
        threading.Thread(target=self._watch, daemon=True, name="pool-watch").start()

    def answer(
        self, data: bytes, arrived: float, key: str, worker: int | None = None
    ) -> tuple[int, dict[str, Any]]:
        """The status and body for request bytes `data` with context `key` (`context_key`),
        from the worker routing picks (or `worker`)."""
        with self._lock:
            if self._closing:
                return 503, bad("shutting-down", "the service is shutting down")
            index = self._route(key) if worker is None else worker
            if index is None:
                limit = QUEUE_PER_WORKER * len(self.workers)
                message = f"all workers have {QUEUE_PER_WORKER} requests in hand ({limit} in all)"
                return 503, bad("busy", message + "; retry later")
            rid, self._next_id = self._next_id, self._next_id + 1
            pending = self._pending[rid] = _Pending(index)
            self.workers[index].busy += 1
            self.workers[index].inbox.put((rid, data, arrived))
        if not pending.done.wait(ANSWER_TIMEOUT):
            with self._lock:
                self._finish(rid, (504, bad("timeout", f"no answer within {ANSWER_TIMEOUT} s")))
        assert pending.reply is not None
        return pending.reply

    def health(self) -> list[dict[str, Any]]:
        with self._lock:
            return [
                {
                    "index": w.index,
                    "pid": w.process.pid,
                    "alive": w.process.is_alive(),
                    "busy": w.busy,
                    "served": w.served,
                    "restarts": w.restarts,
                    "contexts": w.contexts,
                }
                for w in self.workers
            ]

    def close(self, timeout: float = 10.0) -> None:
        """Answer what waits with 503, ask every worker to leave, and end those that do not."""
        with self._lock:
            self._closing = True
            for rid in list(self._pending):
                self._finish(rid, (503, bad("shutting-down", "the service is shutting down")))
            for w in self.workers:
                w.inbox.put(None)
        for w in self.workers:
            w.process.join(timeout)
            if w.process.is_alive():
                w.process.kill()
                w.process.join()

    def _route(self, key: str) -> int | None:
        return route([w.busy for w in self.workers], self._affinity, key)

    def _finish(self, rid: int, reply: tuple[int, dict[str, Any]]) -> None:
        """Answer request `rid` once (under the lock); later replies for it are dropped."""
        pending = self._pending.pop(rid, None)
        if pending is None:
            return
        self.workers[pending.worker].busy -= 1
        pending.reply = reply
        pending.done.set()

    def _collect(self) -> None:
        while True:
            try:
                index, rid, status, body, contexts = self._results.get()
            except (EOFError, OSError):
                return
            with self._lock:
                worker = self.workers[index]
                worker.contexts = contexts
                if rid is not None:
                    worker.served += 1
                    self._finish(rid, (status, body))

    def _watch(self) -> None:
        """Restart a worker that died; its requests are answered with 500 `worker-crashed`."""
        while not self._closing:
            sentinels = {w.process.sentinel: w for w in self.workers}
            for ready in wait(list(sentinels), timeout=0.5):
                with self._lock:
                    if self._closing:
                        return
                    dead = sentinels[ready]
                    code = dead.process.exitcode
                    message = (
                        f"worker {dead.index} stopped (exit code {code}) while it held this "
                        "request; it has been restarted: the request may be sent again"
                    )
                    for rid, p in list(self._pending.items()):
                        if p.worker == dead.index:
                            self._finish(rid, (500, bad("worker-crashed", message)))
                    restarted = self._spawn(dead.index)
                    restarted.restarts = dead.restarts + 1
                    restarted.served = dead.served
                    self.workers[dead.index] = restarted
                    for key in [k for k, i in self._affinity.items() if i == dead.index]:
                        del self._affinity[key]

    def _spawn(self, index: int) -> _Worker:
        inbox = self._mp.Queue()
        process = self._mp.Process(
            target=_serve,
            args=(index, self.rules_dir, self.limits, inbox, self._results, os.getpid()),
            name=f"gracelang-worker-{index}",
            daemon=True,
        )
        process.start()
        return _Worker(index, process, inbox)

    def _await_ready(self, count: int) -> None:
        """Wait for every worker's first message; a RuntimeError if one dies or is late."""
        ready: set[int] = set()
        waited = 0.0
        while len(ready) < count:
            dead = [w for w in self.workers if w.exitcode is not None]
            if dead or waited > START_TIMEOUT:
                self.close(1.0)
                why = f"exited with code {dead[0].exitcode}" if dead else "took too long"
                raise RuntimeError(f"a worker process {why} while starting")
            try:
                index, rid, _, _, _ = self._results.get(timeout=1.0)
            except queue.Empty:
                waited += 1.0
                continue
            if rid is None:
                ready.add(index)


def route(
    busy: list[int], affinity: OrderedDict[str, int], key: str, limit: int = QUEUE_PER_WORKER
) -> int | None:
    """Which server takes a request for context `key`, given each one's requests in hand
    (`busy`) and which last served each context (`affinity`, updated): the one that holds
    `key`'s context unless another has fewer in hand; else the least busy; None when every
    server has `limit` in hand."""
    least = min(range(len(busy)), key=lambda i: (busy[i], i))
    if busy[least] >= limit:
        return None
    held = affinity.get(key)
    index = held if held is not None and busy[held] <= busy[least] else least
    affinity[key] = index
    affinity.move_to_end(key)
    while len(affinity) > AFFINITY_KEYS:
        affinity.popitem(last=False)
    return index


def context_key(body: Any) -> str:
    """What routing keys a decoded request body by: its scene and targets, or a fingerprint of
    its clouds (their sizes and first and last points), and its robot; "" for anything else."""
    context = body.get("context") if isinstance(body, dict) else None
    if not isinstance(context, dict):
        return ""
    if "scene" in context:
        shown = [context.get("scene"), context.get("target"), context.get("targets")]
    else:
        clouds = context.get("clouds") or [context.get("cloud")]
        shown = [_fingerprint(c) for c in clouds if isinstance(c, dict)]
    shown.append(context.get("robot"))
    return hashlib.sha256(json.dumps(shown, default=str).encode()).hexdigest()


def _fingerprint(cloud: dict[str, Any]) -> Any:
    points = cloud.get("points")
    if not isinstance(points, list):
        return None
    return [len(points), points[:4], points[-4:], cloud.get("object_kind")]


def _serve(
    index: int, rules_dir: str, limits: Limits, inbox: Any, results: Any, parent: int
) -> None:
    """A worker's life: warm up, then answer (request id, bytes, arrival) until told to stop
    (None) or the front process is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C stops the front, which stops us
    import torch

    from gracelang.service.grasps import GraspService
    from gracelang.service.replies import respond

    torch.set_num_threads(1)
    import gracelang.optim  # noqa: F401  (warm: the optimizer and torch loaded before serving)

    service = GraspService(rules_dir, limits)
    results.put((index, None, 0, {}, 0))
    while True:
        try:
            message = inbox.get(timeout=PARENT_CHECK)
        except queue.Empty:
            if os.getppid() != parent:
                return
            continue
        if message is None:
            return
        rid, data, arrived = message
        status, body = respond(service, data, arrived)
        results.put((index, rid, int(status), body, len(service.contexts)))
