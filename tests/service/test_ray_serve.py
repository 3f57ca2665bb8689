"""`gracec serve --ray`: the same grasps from either replica, each replica in the health
answer, and the command's wiring (replicas from --workers, the serving line, shutdown, the
install hint when Ray Serve is missing). The service's own checks run against the deployment in
test_service.py."""

from __future__ import annotations

import http.client
import io
import json
import os
import signal
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from gracelang.cli import main
from gracelang.client import GraspClient
from gracelang.service import GraspService
from gracelang.service import ray_serve as ray_module
from tests.service.conftest import RAY_REPLICAS
from tests.service.test_service import cloud


def ask(url: str, body: dict) -> tuple[str, dict]:
    """The replica that answered and its answer."""
    host, port = url.removeprefix("http://").split(":")
    connection = http.client.HTTPConnection(host, int(port), timeout=120)
    try:
        connection.request("POST", "/grasps", json.dumps(body), {"Content-Type": "x"})
        response = connection.getresponse()
        answer = json.loads(response.read())
        assert response.status == 200, answer
        return response.getheader(ray_module.REPLICA_HEADER) or "", answer
    finally:
        connection.close()


@pytest.mark.slow
def test_every_replica_gives_the_grasps_of_the_service_in_process(
    ray_url: str, folders: tuple[Path, Path]
) -> None:
    body = {"rules": "small.grace", "context": {"cloud": cloud(5)}, "seed": 3}
    answers: dict[str, list[Any]] = {}
    with ThreadPoolExecutor(RAY_REPLICAS) as pool:
        for _ in range(5):  # two at once: the context's replica is busy, the other takes one
            for replica, answer in pool.map(lambda _: ask(ray_url, body), range(RAY_REPLICAS)):
                answers.setdefault(replica, []).append(answer["grasps"])
            if len(answers) == RAY_REPLICAS:
                break
    assert len(answers) == RAY_REPLICAS, list(answers)
    expected = GraspService(folders[0]).answer(body)["grasps"]
    assert all(grasps == expected for each in answers.values() for grasps in each)
    health = GraspClient(ray_url).health()
    assert health["ok"] and health["rules_dir"] == str(folders[0])
    assert [r["index"] for r in health["replicas"]] == list(range(RAY_REPLICAS))
    assert {r["replica"] for r in health["replicas"]} == set(answers)
    assert all(r["alive"] and r["served"] >= 1 for r in health["replicas"])


@pytest.mark.slow
def test_a_replica_that_dies_is_restarted_and_its_request_answered(
    ray_url: str, folders: tuple[Path, Path]
) -> None:
    client = GraspClient(ray_url, timeout=120)
    victim = client.health()["replicas"][0]
    pid = int(victim["replica"].rsplit(":", 1)[1])
    os.kill(pid, signal.SIGSTOP)  # holds the request without answering it
    replies: list[Any] = []
    body = {"rules": "small.grace", "context": {"cloud": cloud(11)}, "seed": 0}
    asking = threading.Thread(target=lambda: replies.append(raw_post(ray_url, body)))
    asking.start()  # a context no replica holds goes to the least busy, the first of equals
    while client.health()["replicas"][0]["busy"] == 0:
        time.sleep(0.05)
    os.kill(pid, signal.SIGKILL)
    asking.join(120)
    status, answer = replies[0]  # Serve sent it again, to the restarted replica
    assert status == 200, answer
    assert answer["grasps"] == GraspService(folders[0]).answer(body)["grasps"]
    after = client.health()["replicas"]
    assert all(r["alive"] for r in after) and after[0]["replica"] != victim["replica"]


def raw_post(url: str, body: dict) -> tuple[int, dict]:
    host, port = url.removeprefix("http://").split(":")
    connection = http.client.HTTPConnection(host, int(port), timeout=120)
    try:
        connection.request("POST", "/grasps", json.dumps(body))
        response = connection.getresponse()
        return response.status, json.loads(response.read())
    finally:
        connection.close()


class _Deployed:
    url = "http://127.0.0.1:1"
    closed = False

    def close(self) -> None:
        self.closed = True


def test_serve_ray_deploys_the_replicas_and_takes_them_down(
    monkeypatch: pytest.MonkeyPatch, folders: tuple[Path, Path]
) -> None:
    calls, deployed = [], _Deployed()
    monkeypatch.setattr(ray_module, "start", lambda *a, **k: calls.append((a, k)) or deployed)

    def interrupted() -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(signal, "pause", interrupted)
    monkeypatch.setattr(signal, "signal", lambda *a: None)
    out = io.StringIO()
    argv = ["serve", "--ray", "local", "--workers", "2", "--rules-dir", str(folders[0])]
    assert main(argv, stdout=out, stderr=io.StringIO()) == 0
    ((args, keywords),) = calls
    assert args[0] == "local" and args[3] == 2 and keywords == {"autoscale": 1}
    assert "2 replicas on a local Ray instance" in out.getvalue() and deployed.closed
    out = io.StringIO()
    assert main([*argv, "--autoscale", "3"], stdout=out, stderr=io.StringIO()) == 0
    assert calls[1][1] == {"autoscale": 3}
    assert "2 replicas (each growing to 3 under load) on a local Ray" in out.getvalue()


def test_autoscale_needs_ray(folders: tuple[Path, Path]) -> None:
    err = io.StringIO()
    argv = ["serve", "--autoscale", "2", "--rules-dir", str(folders[0])]
    assert main(argv, stdout=io.StringIO(), stderr=err) == 2
    assert "--autoscale MAX needs --ray" in err.getvalue()


def test_serve_ray_without_ray_serve_names_the_extra(
    monkeypatch: pytest.MonkeyPatch, folders: tuple[Path, Path]
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    err = io.StringIO()
    argv = ["serve", "--ray", "local", "--rules-dir", str(folders[0])]
    assert main(argv, stdout=io.StringIO(), stderr=err) == 3
    assert "Ray Serve is not installed" in err.getvalue()
    assert "pip install 'gracelang[serve]'" in err.getvalue()


class _Request:
    """The little of a Starlette request that the front reads."""

    def __init__(self, method: str = "POST", body: bytes = b'{"rules": "small.grace"}') -> None:
        self.method, self._body = method, body
        self.url = type("URL", (), {"path": "/grasps" if method == "POST" else "/health"})()
        self.headers = {"content-length": str(len(body))}

    async def body(self) -> bytes:
        return self._body


class _SlowReplica:
    """A replica handle whose one answer waits for `release`."""

    def __init__(self) -> None:
        import asyncio

        self.release = asyncio.Event()
        self.answer = type("Method", (), {"remote": self._answer})()

    async def _answer(self, data: bytes, arrived: float) -> tuple[int, dict, str]:
        await self.release.wait()
        return 200, {"grasps": []}, "replica-0"


def test_a_draining_front_refuses_new_requests_and_answers_those_in_hand(
    folders: tuple[Path, Path],
) -> None:
    """Taking the deployment down answers what arrives with 503 `shutting-down`, as
    `--workers` does, and lets the request in hand be answered first."""
    pytest.importorskip("starlette", reason="Ray Serve: pip install 'gracelang[serve]'")
    import asyncio

    from gracelang.service import Limits

    async def scenario() -> tuple[int, int, bytes, int]:
        replica = _SlowReplica()
        front = ray_module.GraspFront(str(folders[0]), Limits(), 1, replica)
        in_hand = asyncio.ensure_future(front(_Request()))
        await asyncio.sleep(0.01)  # routed: the replica holds it
        draining = asyncio.ensure_future(front.drain(wait=5.0))
        await asyncio.sleep(0.01)
        refused = await asyncio.wait_for(front(_Request()), 5.0)  # not held by the replica
        assert not draining.done()  # the request in hand is still being answered
        replica.release.set()
        left = await draining
        return (await in_hand).status_code, refused.status_code, refused.body, left

    answered, refused, body, left = asyncio.run(scenario())
    assert answered == 200 and left == 0
    assert refused == 503 and json.loads(body)["error"]["kind"] == "shutting-down"
