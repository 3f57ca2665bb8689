"""`gracec serve --workers 2`: the same answers from either worker, routing by context, a
crashed worker restarted with its request answered, and a clean shutdown."""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from gracelang.client import GraspClient
from gracelang.service import GraspService, Limits, WorkerPool, make_pool_server
from gracelang.service.workers import context_key
from tests.service.test_service import RULES, cloud


@pytest.fixture(scope="module")
def rules(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("workers")
    (folder / "small.grace").write_text(RULES)
    return folder


@pytest.fixture(scope="module")
def pool(rules: Path) -> Iterator[WorkerPool]:
    pool = WorkerPool(rules, Limits(), 2)
    yield pool
    processes = [w.process for w in pool.workers]
    pool.close()
    assert [p.exitcode for p in processes] == [0, 0]  # each left when asked


@pytest.fixture(scope="module")
def url(pool: WorkerPool) -> Iterator[str]:
    server = make_pool_server(pool, "127.0.0.1", 0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


def body(seed: int = 0, **context: object) -> dict:
    return {"rules": "small.grace", "context": context or {"cloud": cloud()}, "seed": seed}


def test_either_worker_gives_the_same_grasps_as_the_service_in_process(
    pool: WorkerPool, rules: Path
) -> None:
    data = json.dumps(body(seed=4)).encode()
    first = pool.answer(data, time.time(), "a", worker=0)
    second = pool.answer(data, time.time(), "a", worker=1)
    again = pool.answer(data, time.time(), "a", worker=0)  # after other requests on it
    assert first[0] == second[0] == 200
    assert first[1]["grasps"] == second[1]["grasps"] == again[1]["grasps"]
    assert first[1]["grasps"] == GraspService(rules).answer(body(seed=4))["grasps"]


def test_requests_for_one_context_go_to_the_worker_that_holds_it(
    pool: WorkerPool, url: str
) -> None:
    client = GraspClient(url, timeout=120)
    before = [w["served"] for w in client.health()["workers"]]
    for seed in range(3):
        client.grasps("small.grace", cloud=cloud(7), seed=seed)
    after = client.health()["workers"]
    assert sorted(a["served"] - b for a, b in zip(after, before, strict=True)) == [0, 3]
    assert all(w["alive"] for w in after) and len(after) == 2


def test_context_keys_follow_scene_target_and_cloud() -> None:
    assert context_key(body(context=None)) != context_key(body(seed=1, scene="shelf"))
    assert context_key(body(0, scene="shelf")) == context_key(body(5, scene="shelf"))
    assert context_key(body(0, scene="shelf", target="mug")) != context_key(body(0, scene="shelf"))
    assert context_key(body(cloud=cloud(1))) != context_key(body(cloud=cloud(2)))
    assert context_key([]) == ""


def test_a_crashed_worker_is_restarted_and_its_request_answered(pool: WorkerPool) -> None:
    victim = pool.workers[0].process
    os.kill(victim.pid, signal.SIGSTOP)  # holds the request without answering it
    replies: list[tuple[int, dict]] = []
    data = json.dumps(body()).encode()
    asking = threading.Thread(
        target=lambda: replies.append(pool.answer(data, time.time(), "b", worker=0))
    )
    asking.start()
    while pool.workers[0].busy == 0:
        time.sleep(0.01)
    os.kill(victim.pid, signal.SIGKILL)
    asking.join(60)
    status, answer = replies[0]
    assert status == 500 and answer["error"]["kind"] == "worker-crashed"
    assert "restarted" in answer["error"]["message"]
    status, answer = pool.answer(data, time.time(), "b", worker=0)  # the new worker 0
    assert status == 200 and answer["ok"]
    assert pool.health()[0]["restarts"] == 1 and pool.workers[0].process.pid != victim.pid
