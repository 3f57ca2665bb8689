"""`gracec serve --ray`: the same grasps from either replica, each replica in the health
answer, and the command's wiring (replicas from --workers, the serving line, shutdown, the
install hint when Ray Serve is missing). The service's own checks run against the deployment in
test_service.py."""

from __future__ import annotations

import http.client
import io
import json
import signal
import sys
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


class _Deployed:
    url = "http://127.0.0.1:1"
    closed = False

    def close(self) -> None:
        self.closed = True


def test_serve_ray_deploys_the_replicas_and_takes_them_down(
    monkeypatch: pytest.MonkeyPatch, folders: tuple[Path, Path]
) -> None:
    calls, deployed = [], _Deployed()
    monkeypatch.setattr(ray_module, "start", lambda *a: calls.append(a) or deployed)

    def interrupted() -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(signal, "pause", interrupted)
    monkeypatch.setattr(signal, "signal", lambda *a: None)
    out = io.StringIO()
    argv = ["serve", "--ray", "local", "--workers", "2", "--rules-dir", str(folders[0])]
    assert main(argv, stdout=out, stderr=io.StringIO()) == 0
    assert calls[0][0] == "local" and calls[0][3] == 2
    assert "2 replicas on a local Ray instance" in out.getvalue() and deployed.closed


def test_serve_ray_without_ray_serve_names_the_extra(
    monkeypatch: pytest.MonkeyPatch, folders: tuple[Path, Path]
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    err = io.StringIO()
    argv = ["serve", "--ray", "local", "--rules-dir", str(folders[0])]
    assert main(argv, stdout=io.StringIO(), stderr=err) == 3
    assert "Ray Serve is not installed" in err.getvalue()
    assert "pip install 'gracelang[serve]'" in err.getvalue()
