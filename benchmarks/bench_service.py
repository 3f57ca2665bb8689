"""The warm grasp service (`gracec serve`) end to end, through `gracelang.client`.

    python benchmarks/bench_service.py [--requests 100] [--bad 10]

Starts `gracec serve` as a subprocess on a free loopback port, perceives the shelf here once
and sends its cloud (target mask, part labels, base pose) with rules/handover.grace: the first
request (compiles, loads the backends, builds the criteria's caches) and a second one, timed
on the client side. Then `--requests` sequential requests with `--bad` malformed ones mixed in
(bad JSON, unknown rules, a `use` outside the folder, bad overrides, an oversized body): each
must get an answer, a clear error for the bad ones, and the service's resident memory
(VmRSS) is read before and after. Targets: second request ≤ 1.5 s; every request
answered; RSS growth < 100 MB and ≤ 1.5 GB in all.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang import sim
from gracelang.client import GraspClient, ServiceError

ROOT = Path(__file__).parents[1]
BAD = [  # (what, raw body) sent as-is
    ("bad JSON", b'{"rules": '),
    ("unknown rules", json.dumps({"rules": {"path": "nope.grace"}, "context": {}}).encode()),
    ("use outside", json.dumps({"rules": {"text": 'use "/etc/passwd"\n'}, "context": {}}).encode()),
    ("not an object", b"[1, 2, 3]"),
]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def shelf_cloud() -> dict:
    with sim.build_world("shelf") as world:
        target = world.scene.target
        context = sim.perceive(world, target=target).context(target)
    obj, env = context.object, context.environment_points
    return {
        "points": [*obj.points.tolist(), *env.tolist()],
        "target_mask": [True] * len(obj.points) + [False] * len(env),
        "normals": [*obj.normals.tolist(), *([[0.0, 0.0, 1.0]] * len(env))],
        "part_labels": [*obj.part_labels.tolist(), *([0] * len(env))],
        "part_names": list(obj.part_names),
        "object_kind": obj.kind,
        "T_world_base": context.T_world_base.tolist(),
    }


def post_raw(port: int, body: bytes, length: int | None = None) -> int:
    """Send `body` (declared as `length` bytes) and return the HTTP status of the answer."""
    head = b"POST /grasps HTTP/1.0\r\nContent-Length: %d\r\n\r\n" % (length or len(body))
    with socket.create_connection(("127.0.0.1", port), timeout=120) as s:
        s.sendall(head + body)
        reply = b""
        while chunk := s.recv(65536):
            reply += chunk
    return int(reply.split()[1])


def wait_until_up(client: GraspClient, server: subprocess.Popen) -> None:
    for _ in range(600):
        if server.poll() is not None:
            raise SystemExit(f"gracec serve exited with {server.returncode}")
        try:
            client.health()
            return
        except ServiceError:
            time.sleep(0.1)
    raise SystemExit("gracec serve did not come up")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=100)
    parser.add_argument("--bad", type=int, default=10)
    args = parser.parse_args()
    print(f"machine: {machine()}; load {os.getloadavg()[0]:.1f}")
    port = free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-m", "gracelang.cli", "serve", "--port", str(port)]
    server = subprocess.Popen(command, cwd=ROOT, env=env, stdout=subprocess.DEVNULL)
    try:
        client = GraspClient(f"http://127.0.0.1:{port}", timeout=300)
        cloud = shelf_cloud()
        wait_until_up(client, server)
        body = json.dumps({"rules": {"path": "handover.grace"}, "context": {"cloud": cloud}})
        print(f"shelf cloud: {len(cloud['points'])} points, request {len(body) / 1e6:.1f} MB")
        for n in (1, 2):
            start = time.perf_counter()
            answer = client.grasps("handover.grace", cloud=cloud, seed=n)
            print(
                f"request {n}: {time.perf_counter() - start:6.2f} s (client), "
                f"{answer['timings']['request']:.2f} s in the service, cached {answer['cached']}, "
                f"best U {answer['utility'][0]:.3f}"
            )
        bad = [
            *BAD,
            (
                "bad overrides",
                body.replace('"context"', '"overrides": {"samples": -1}, "context"', 1).encode(),
            ),
            ("oversized", b""),
        ]
        before = rss_mb(server.pid)
        bad_every = max(1, args.requests // max(1, args.bad))
        times, refused = [], 0
        for i in range(args.requests):
            if args.bad and i % bad_every == bad_every - 1 and refused < args.bad:
                what, raw = bad[refused % len(bad)]
                length = 10**9 if what == "oversized" else None
                status = post_raw(port, raw, length)
                assert status in (400, 413, 422), (what, status)
                refused += 1
                continue
            start = time.perf_counter()
            client.grasps("handover.grace", cloud=cloud, seed=i)
            times.append(time.perf_counter() - start)
        after = rss_mb(server.pid)
        times.sort()
        print(
            f"{args.requests} sequential requests: {len(times)} answered with grasps, {refused} "
            f"malformed refused (400/413/422), median {times[len(times) // 2]:.2f} s, "
            f"max {times[-1]:.2f} s"
        )
        print(
            f"service resident memory: {before:.0f} MB after 2 requests, {after:.0f} MB after "
            f"{args.requests + 2} (growth {after - before:+.0f} MB; targets < 100 MB, ≤ 1.5 GB)"
        )
        client.health()
    finally:
        server.terminate()
        server.wait(timeout=30)


if __name__ == "__main__":
    main()
