"""`gracec serve` on the loopback address: good and bad requests, a client that goes away, and
the service still answering after each; every test that takes `url` runs against the
in-process server and against the Ray Serve deployment (2 replicas, a local Ray instance,
`-m slow`)."""

from __future__ import annotations

import json
import socket
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from gracelang.client import GraspClient, ServiceError
from gracelang.service import GraspService, make_server
from gracelang.service import http as service_module
from gracelang.service.replies import MAX_BODY

RULES = """
criterion clear = collision.boxes(clearance = 2.5 mm)
criterion holds = intention.region(task = "hold", radius = 1 cm)
priority 1: holds
priority 2: clear
optimize grace(samples = 8, steps = 1, inner_steps = 1, perturbations = 2)
"""
SECRET = "criterion secret = this line must never appear in an answer"


def cloud(seed: int = 0) -> dict:
    """A 7 cm x 10 cm cylinder (the target) standing on a 40 cm square of table."""
    rng = np.random.default_rng(seed)
    angle, z = rng.uniform(0, 2 * np.pi, 400), rng.uniform(0.0, 0.10, 400)
    mug = np.column_stack([0.5 + 0.035 * np.cos(angle), 0.035 * np.sin(angle), z])
    table = np.column_stack([rng.uniform(0.3, 0.7, 600), rng.uniform(-0.2, 0.2, 600)])
    points = np.concatenate([mug, np.column_stack([table, np.zeros(600)])])
    mask = np.arange(len(points)) < len(mug)
    return {
        "points": points.tolist(),
        "target_mask": mask.tolist(),
        "part_labels": [0] * len(points),
        "part_names": ["body"],
        "object_kind": "mug",
        "T_world_base": np.eye(4).tolist(),
    }


@pytest.fixture(scope="module", params=["in-process", pytest.param("ray", marks=pytest.mark.slow)])
def url(request: pytest.FixtureRequest, folders: tuple[Path, Path]) -> Iterator[str]:
    """The service's URL: the standard library's server in this process, or Ray Serve's."""
    if request.param == "ray":
        yield request.getfixturevalue("ray_url")
        return
    server = make_server(GraspService(folders[0]), "127.0.0.1", 0)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def the_cloud() -> dict:
    return cloud()


def client(url: str) -> GraspClient:
    return GraspClient(url, timeout=60)


def still_answers(url: str, the_cloud: dict) -> None:
    answer = client(url).grasps("small.grace", cloud=the_cloud, seed=1)
    assert answer["ok"] and len(answer["grasps"]) == 8


def raw(url: str, data: bytes) -> tuple[int, dict]:
    host, port = url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=30) as s:
        s.sendall(data)
        reply = b""
        while chunk := s.recv(65536):
            reply += chunk
    head, _, body = reply.partition(b"\r\n\r\n")
    return int(head.split()[1]), json.loads(body)


def post(body: bytes, length: int | None = None) -> bytes:
    n = len(body) if length is None else length
    return b"POST /grasps HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n" % n + body


def test_good_request_gives_ranked_grasps_and_caches(url: str, the_cloud: dict) -> None:
    first = client(url).grasps("small.grace", cloud=the_cloud, seed=0)
    again = client(url).grasps("small.grace", cloud=the_cloud, seed=0)
    assert np.asarray(first["grasps"]).shape == (8, 4, 4)
    assert set(first["probabilities"]) == {"clear", "holds"}
    assert first["utility"] == sorted(first["utility"], reverse=True)
    assert np.asarray(first["level_probabilities"]).shape == (8, 2)
    assert again["cached"] == {"rules": True, "context": True}
    assert again["grasps"] == first["grasps"]  # same seed, same grasps


def test_rules_text_may_use_files_inside_the_folder(url: str, the_cloud: dict) -> None:
    text = 'use "shared.grace"\ncriterion h = intention.region(task = "hold")\n'
    text += "priority 1: h\npriority 2: clear\noptimize grace(samples = 8, steps = 1)\n"
    answer = client(url).grasps(text=text, cloud=the_cloud, seed=0)
    assert set(answer["criteria"]) == {"h", "clear"}


def test_malformed_json_is_refused_and_service_answers(url: str, the_cloud: dict) -> None:
    status, body = raw(url, post(b"{not json"))
    assert status == 400 and body["error"]["kind"] == "bad-json"
    status, body = raw(url, post(b"[1, 2]"))
    assert status == 400 and "JSON object" in body["error"]["message"]
    still_answers(url, the_cloud)


@pytest.mark.parametrize(
    ("rules", "message"),
    [
        ({"path": "nope.grace"}, "no rules file"),
        ({"path": "../outside/secret.grace"}, "outside"),
        ({"path": "link.grace"}, "outside"),
        ({"text": 'use "../outside/secret.grace"\n'}, "outside"),
        ({"text": 'use "link.grace"\n'}, "outside"),
    ],
)
def test_rules_outside_the_folder_are_refused_without_quoting(
    url: str, the_cloud: dict, rules: dict, message: str
) -> None:
    body = json.dumps({"rules": rules, "context": {"cloud": the_cloud}}).encode()
    status, answer = raw(url, post(body))
    assert status == 400 and message in answer["error"]["message"]
    assert "secret" not in json.dumps(answer["error"]).replace("secret.grace", "")
    still_answers(url, the_cloud)


def test_bad_overrides_and_diagnostics_are_explained(url: str, the_cloud: dict) -> None:
    with pytest.raises(ServiceError) as bad:
        client(url).grasps("small.grace", cloud=the_cloud, overrides={"samples": -3})
    assert bad.value.status == 422 and bad.value.kind == "bad-overrides"
    with pytest.raises(ServiceError) as unknown:
        client(url).grasps("small.grace", cloud=the_cloud, overrides={"sample": 3})
    assert "unknown parameter 'sample'" in str(unknown.value)
    with pytest.raises(ServiceError) as source:
        client(url).grasps(text="criterion x = collision.boxs()\npriority 1: x\n", cloud=the_cloud)
    assert source.value.kind == "diagnostics" and "collision.boxes" in source.value.diagnostics
    still_answers(url, the_cloud)


def test_bad_context_is_refused(url: str, the_cloud: dict) -> None:
    bad = {**the_cloud, "points": [[0.0, 0.0]]}
    with pytest.raises(ServiceError, match=r"cloud.points' must have shape \(N x 3\)"):
        client(url).grasps("small.grace", cloud=bad)
    with pytest.raises(ServiceError, match="outside"):
        client(url).grasps("small.grace", scene="../outside/secret.grace")
    still_answers(url, the_cloud)


def test_oversized_body_is_refused_unread(url: str, the_cloud: dict) -> None:
    status, answer = raw(url, post(b"{}", length=MAX_BODY + 1))
    assert status == 413 and answer["error"]["kind"] == "too-large"
    still_answers(url, the_cloud)


def test_client_that_disconnects_mid_request(url: str, the_cloud: dict) -> None:
    host, port = url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=10) as s:
        s.sendall(post(b'{"rules": ', length=5000))  # promises 5000 bytes, sends 10, leaves
    still_answers(url, the_cloud)


def test_client_that_stalls_is_dropped_after_the_read_timeout(
    url: str, the_cloud: dict, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(service_module._InProcess, "timeout", 0.5)
    host, port = url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=10) as s:
        s.sendall(post(b'{"rules": ', length=5000))  # and then nothing, connection kept open
        still_answers(url, the_cloud)  # served once the stalled one timed out


def test_client_errors_are_clear() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # nothing listens here once closed
    with pytest.raises(ServiceError, match="cannot reach the grasp service"):
        GraspClient(f"http://127.0.0.1:{port}", timeout=2).health()
    with socket.socket() as silent:  # accepts the connection, never answers
        silent.bind(("127.0.0.1", 0))
        silent.listen(1)
        url = f"http://127.0.0.1:{silent.getsockname()[1]}"
        with pytest.raises(ServiceError, match=r"did not answer within 0\.5 s") as e:
            GraspClient(url, timeout=0.5).health()
        assert e.value.kind == "timeout"
    with pytest.raises(ServiceError, match="http://HOST:PORT"):
        GraspClient("ftp://x")


def test_client_sends_batches_and_deadlines(url: str, the_cloud: dict) -> None:
    batch = client(url).grasps("small.grace", clouds=[the_cloud, cloud(3)], seed=0, deadline=30)
    single = client(url).grasps("small.grace", cloud=the_cloud, seed=0)
    assert len(batch["results"]) == 2 and batch["results"][0]["grasps"] == single["grasps"]
    assert batch["results"][0]["params"]["deadline"] == 15  # two contexts share the budget
    with pytest.raises(ServiceError, match="one of a scene, a cloud or clouds"):
        client(url).grasps("small.grace", scene="shelf", cloud=the_cloud)


def test_a_scene_request_gets_the_best_grasps_arm_motions(url: str, the_cloud: dict) -> None:
    from gracelang.sim.motion.trajectory import Trajectory

    answer = client(url).grasps("small.grace", scene="diner", seed=0, trajectories=3)
    motions = answer["trajectories"]
    assert [m["rank"] for m in motions] == [1, 2, 3]
    planned = [Trajectory.from_json(m["trajectory"]) for m in motions if "trajectory" in m]
    assert planned, [m.get("failure") for m in motions]  # the spatula has reachable grasps
    for trajectory in planned:
        assert trajectory.joint_names[0] == "panda_joint1"
        assert [s.name for s in trajectory.segments][:2] == ["transit", "approach"]
    for m in motions:
        assert set(m) in ({"rank", "trajectory"}, {"rank", "failure"})
    assert answer["timings"]["trajectories"] > 0
    with pytest.raises(ServiceError, match="a cloud has no world") as e:
        client(url).grasps("small.grace", cloud=the_cloud, trajectories=1)
    assert e.value.kind == "bad-request"
    with pytest.raises(ServiceError, match="cap of 10") as e:
        client(url).grasps("small.grace", scene="diner", trajectories=11)
    assert e.value.kind == "over-limit"
    with pytest.raises(ServiceError, match="whole number"):
        client(url).grasps("small.grace", scene="diner", trajectories=-1)


def test_a_request_names_the_robot_its_grasps_are_for(url: str, the_cloud: dict) -> None:
    """The 2F-85's hand boxes are not the Panda hand's: the same request and seed judge the
    same grasps differently; a robot that is not shipped is refused with the names."""
    panda = client(url).grasps("small.grace", cloud=the_cloud, seed=0)
    ur5e = client(url).grasps("small.grace", cloud=the_cloud, seed=0, robot="ur5e_2f85")
    assert ur5e["ok"] and np.asarray(ur5e["grasps"]).shape == (8, 4, 4)
    assert ur5e["grasps"] != panda["grasps"] or ur5e["probabilities"] != panda["probabilities"]
    again = client(url).grasps("small.grace", cloud=the_cloud, seed=0, robot="panda")
    assert again["grasps"] == panda["grasps"]  # "panda" is the default
    with pytest.raises(ServiceError, match=r"shipped robots \[.*'ur5e_2f85'.*not 'r2d2'") as e:
        client(url).grasps("small.grace", cloud=the_cloud, robot="r2d2")
    assert e.value.kind == "bad-request"
    with pytest.raises(ServiceError, match="shipped robots"):
        client(url).grasps("small.grace", cloud=the_cloud, robot="../robots/panda.toml")


@pytest.mark.slow
def test_a_scene_request_plans_the_motions_of_the_robot_it_names(url: str) -> None:
    from gracelang.robots import resolve_robot
    from gracelang.sim.motion.trajectory import Trajectory

    answer = client(url).grasps(
        "small.grace", scene="bowl", seed=0, trajectories=2, robot="ur5e_2f85"
    )
    planned = [
        Trajectory.from_json(m["trajectory"]) for m in answer["trajectories"] if "trajectory" in m
    ]
    assert planned, [m.get("failure") for m in answer["trajectories"]]
    arm = [j.name for j in resolve_robot("ur5e_2f85").arm.joints]
    for trajectory in planned:
        assert list(trajectory.joint_names) == arm
