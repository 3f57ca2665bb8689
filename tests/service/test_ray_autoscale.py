"""`gracec serve --ray local --autoscale 2`: one deployment that Serve's autoscaler grows to a
second replica while requests queue for it; both replicas give the same grasps."""

from __future__ import annotations

import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import pytest

from gracelang.service import GraspService
from tests.service.conftest import RAY_CPUS
from tests.service.test_ray_serve import ask
from tests.service.test_service import cloud

GROW_WITHIN = 240.0  # [s] for the autoscaler to start the second replica under load


@pytest.fixture(scope="module")
def autoscaled(folders: tuple[Path, Path]) -> Iterator[str]:
    pytest.importorskip("ray.serve", reason="Ray Serve: pip install 'gracelang[serve]'")
    from gracelang.service import Limits
    from gracelang.service.ray_serve import start

    deployed = start("local", folders[0], Limits(), 1, "127.0.0.1", 0, RAY_CPUS, autoscale=2)
    yield deployed.url
    deployed.close()


@pytest.mark.slow
def test_a_deployment_under_load_grows_a_replica_that_answers_the_same(
    autoscaled: str, folders: tuple[Path, Path]
) -> None:
    body = {"rules": "small.grace", "context": {"cloud": cloud(4)}, "seed": 2}
    body["overrides"] = {"steps": 6}  # a second or so each, so that requests queue
    answers: dict[str, list[Any]] = {}
    deadline = time.monotonic() + GROW_WITHIN
    with ThreadPoolExecutor(4) as pool:
        while len(answers) < 2 and time.monotonic() < deadline:
            for replica, answer in pool.map(lambda _: ask(autoscaled, body), range(4)):
                answers.setdefault(replica, []).append(answer["grasps"])
    assert len(answers) == 2, f"one replica answered everything: {list(answers)}"
    expected = GraspService(folders[0]).answer(body)["grasps"]
    assert all(grasps == expected for each in answers.values() for grasps in each)
