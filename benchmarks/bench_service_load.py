"""`gracec serve` under concurrent, mixed load on the loopback address.

    python benchmarks/bench_service_load.py [--workers 2] [--requests 500] [--clients 8]
        [--bad 0.2] [--max-seconds 900]
    python benchmarks/bench_service_load.py --compare-workers [--requests 64] [--clients 8]
        [--shelf]

Starts `gracec serve --workers N` as a subprocess on a free 127.0.0.1 port with a temporary
rules folder holding one small rules file (a 7 cm cup on a table, as a cloud: collision.boxes
and intention.region, GRaCE-OPT with 16 samples and 3 iterations, so that 500 requests fit in
minutes on two cores; the handover figure is benchmarks/bench_service_deadline.py's). Then
`--clients` threads send `--requests` requests, each on its own connection and read to the
end, drawn (seeded) from this mix:

- good: the cup cloud, one of four seeds; some with a deadline that cuts them (steps 60,
  deadline 0.15 s: 200 with `deadline_cut`, or 422 deadline when the budget went while the
  request waited for a worker), some from a client that stalls 1.5 s halfway
  through its body (still 200);
- bad (`--bad` of all): malformed JSON (400 bad-json), an unknown key (400 bad-request),
  samples over the cap (422 over-limit), a deadline too short for the first scoring
  (422 deadline), a body over the size limit (413 too-large, unread).

Every reply is checked: exactly one HTTP response per connection, its JSON complete, the
expected status and error kind, a non-empty message; a good answer's grasps equal the warm-up
answer for its seed. The service's resident memory (its process and the workers, VmRSS) is
sampled every 0.5 s from the end of a warm-up (one request per seed, then 2 x clients at
once, so that every worker holds its caches). Reported: throughput, p50/p95/p99 latency (all
and good), errors by kind, unanswered, answered twice, RSS over time. Acceptance: no request
unanswered or answered twice, every bad one a 4xx with a message, RSS growth < 100 MB, and a
good request answered correctly at the end. `--compare-workers` runs only good requests (no
deadline, no stall) against 1 and then 2 workers and prints the requests per second of each;
with `--shelf` they are the shipped rules/handover.grace on the built-in shelf (about 1.5 s of
optimization each), so that the figure is that of the work a robot asks for rather than of the
small cup requests, whose parsing and answering weigh as much as their optimization.
"""

from __future__ import annotations

import argparse
import json
import os
import queue
import random
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

ROOT = Path(__file__).parents[1]
RULES = """
criterion clear = collision.boxes(clearance = 2.5 mm)
criterion holds = intention.region(task = "hold", radius = 1 cm)
priority 1: holds
priority 2: clear
optimize grace(samples = 16, steps = 3, inner_steps = 1, perturbations = 2, pool = 32)
"""
SEEDS = 4
MAX_BODY = 32 * 1024 * 1024  # gracelang.service.replies.MAX_BODY


def cup_cloud(seed: int = 0) -> dict:
    """A 7 cm x 10 cm cylinder (the target) standing on a 40 cm square of table."""
    rng = np.random.default_rng(seed)
    angle, z = rng.uniform(0, 2 * np.pi, 400), rng.uniform(0.0, 0.10, 400)
    cup = np.column_stack([0.5 + 0.035 * np.cos(angle), 0.035 * np.sin(angle), z])
    table = np.column_stack([rng.uniform(0.3, 0.7, 600), rng.uniform(-0.2, 0.2, 600)])
    points = np.concatenate([cup, np.column_stack([table, np.zeros(600)])])
    return {
        "points": points.round(5).tolist(),
        "target_mask": (np.arange(len(points)) < len(cup)).tolist(),
        "part_labels": [0] * len(points),
        "part_names": ["body"],
        "object_kind": "mug",
    }


@dataclass
class Job:
    kind: str
    body: bytes
    status: int  # expected
    error: str | None = None  # expected error kind
    seed: int | None = None  # good: compared with the warm-up answer
    stall: bool = False
    declared: int | None = None  # Content-Length sent, if not len(body)


@dataclass
class Reply:
    job: Job
    status: int | None
    body: dict | None
    seconds: float
    responses: int  # HTTP responses read on the connection
    problem: str = ""


def good(cloud: dict, seed: int, **extra: object) -> bytes:
    request = {"rules": "load.grace", "context": {"cloud": cloud}, "seed": seed, **extra}
    return json.dumps(request).encode()


def jobs(count: int, bad: float, cloud: dict, rng: random.Random) -> list[Job]:
    bads = [
        (
            "bad-json",
            lambda: Job("bad-json", b'{"rules": "load.grace", "context": ', 400, "bad-json"),
        ),
        (
            "unknown-key",
            lambda: Job("unknown-key", b'{"rules": "load.grace", "colour": 1}', 400, "bad-request"),
        ),
        (
            "over-cap",
            lambda: Job(
                "over-cap", good(cloud, 0, overrides={"samples": 100_000}), 422, "over-limit"
            ),
        ),
        (
            "deadline-impossible",
            lambda: Job("deadline-impossible", good(cloud, 0, deadline=1e-5), 422, "deadline"),
        ),
        ("too-large", lambda: Job("too-large", b"{}", 413, "too-large", declared=MAX_BODY + 1)),
    ]
    out = []
    for _ in range(count):
        r = rng.random()
        if r < bad:
            out.append(rng.choice(bads)[1]())
            continue
        seed = rng.randrange(SEEDS)
        if r < bad + 0.05:
            out.append(Job("stalled", good(cloud, seed), 200, seed=seed, stall=True))
        elif r < bad + 0.10:
            body = good(cloud, seed, deadline=0.15, overrides={"steps": 60})
            out.append(Job("deadline-cut", body, 200))
        else:
            out.append(Job("good", good(cloud, seed), 200, seed=seed))
    return out


def send(port: int, job: Job) -> Reply:
    """One connection: the request (stalling halfway if asked), then everything it answers."""
    length = job.declared if job.declared is not None else len(job.body)
    head = b"POST /grasps HTTP/1.1\r\nHost: x\r\nContent-Length: %d\r\n\r\n" % length
    start = time.perf_counter()
    raw = b""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=300) as s:
            if job.stall:
                half = len(job.body) // 2
                s.sendall(head + job.body[:half])
                time.sleep(1.5)
                s.sendall(job.body[half:])
            else:
                s.sendall(head + job.body)
            while chunk := s.recv(1 << 16):
                raw += chunk
    except OSError as e:
        return Reply(job, None, None, time.perf_counter() - start, 0, f"connection: {e}")
    seconds = time.perf_counter() - start
    return parse(job, raw, seconds)


def parse(job: Job, raw: bytes, seconds: float) -> Reply:
    if not raw:
        return Reply(job, None, None, seconds, 0, "no answer")
    head, _, rest = raw.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    length = next(
        (
            int(v)
            for k, _, v in (h.partition(":") for h in lines[1:])
            if k.lower() == "content-length"
        ),
        None,
    )
    if length is None:
        return Reply(job, status, None, seconds, 1, "no Content-Length")
    body, extra = rest[:length], rest[length:]
    responses = 1 + extra.count(b"HTTP/1.")
    try:
        answer = json.loads(body)
    except json.JSONDecodeError:
        return Reply(job, status, None, seconds, responses, "incomplete JSON")
    return Reply(job, status, answer, seconds, responses)


def check(reply: Reply, reference: dict[int, list]) -> str:
    """What is wrong with `reply` ("" if nothing)."""
    job, body = reply.job, reply.body
    if reply.problem:
        return reply.problem
    if reply.responses != 1:
        return f"{reply.responses} responses on one connection"
    if job.kind == "deadline-cut" and reply.status == 422:  # its budget went while queued
        job = Job(job.kind, job.body, 422, "deadline")
    if reply.status != job.status:
        return f"status {reply.status}, expected {job.status}: {json.dumps(body)[:200]}"
    assert body is not None
    if job.status == 200:
        if job.seed is not None and body["grasps"] != reference[job.seed]:
            return "grasps differ from the warm-up answer for the same seed"
        if job.kind == "deadline-cut" and not body["deadline_cut"]:
            return "the deadline did not cut the run"
        return ""
    error = body.get("error", {})
    if error.get("kind") != job.error or not error.get("message"):
        return f"error {error}, expected kind {job.error} with a message"
    return ""


def rss_mb(pid: int) -> float:
    """VmRSS of `pid` and its children [MB]."""
    total, todo = 0.0, [pid]
    while todo:
        p = todo.pop()
        try:
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) / 1024
            children = Path(f"/proc/{p}/task/{p}/children").read_text().split()
        except OSError:
            continue
        todo += [int(c) for c in children]
    return total


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_service(rules: Path, workers: int) -> tuple[subprocess.Popen, int]:
    port = free_port()
    command = [sys.executable, "-m", "gracelang.cli", "serve", "--port", str(port)]
    command += ["--rules-dir", str(rules), "--workers", str(workers)]
    command += ["--limits", "samples=1000,steps=100"]
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, text=True)
    assert process.stdout is not None
    line = process.stdout.readline()  # "serving ..." once the workers are ready
    if not line.startswith("serving"):
        raise SystemExit(f"the service did not start: {line!r}")
    return process, port


def warm_up(port: int, make: Callable[[int], bytes], clients: int) -> dict[int, list]:
    """The answer for each seed (`make(seed)`: a good request's body); then 2 x `clients` good
    requests at once, so that every worker has built its caches before memory is first read."""
    reference = {}
    for seed in range(SEEDS):
        reply = send(port, Job("good", make(seed), 200))
        assert reply.status == 200 and reply.body, reply
        reference[seed] = reply.body["grasps"]
    todo = [Job("good", make(i % SEEDS), 200) for i in range(2 * clients)]
    threads = [threading.Thread(target=send, args=(port, job)) for job in todo]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return reference


def run_load(
    port: int, pid: int, todo: list[Job], clients: int, max_seconds: float, reference: dict
) -> tuple[list[Reply], float, list[tuple[float, float]], int]:
    pending: queue.Queue[Job] = queue.Queue()
    for job in todo:
        pending.put(job)
    replies: list[Reply] = []
    lock = threading.Lock()
    start = time.perf_counter()
    stop = threading.Event()

    def client() -> None:
        while time.perf_counter() - start < max_seconds:
            try:
                job = pending.get_nowait()
            except queue.Empty:
                return
            reply = send(port, job)
            with lock:
                replies.append(reply)

    rss: list[tuple[float, float]] = []

    def sample() -> None:
        while not stop.wait(0.5):
            rss.append((time.perf_counter() - start, rss_mb(pid)))

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    threads = [threading.Thread(target=client) for _ in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - start
    stop.set()
    return replies, wall, rss, pending.qsize()


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def mixed(args: argparse.Namespace, rules: Path, cloud: dict) -> int:
    process, port = start_service(rules, args.workers)
    try:
        reference = warm_up(port, partial(good, cloud), args.clients)
        before = rss_mb(process.pid)
        todo = jobs(args.requests, args.bad, cloud, random.Random(0))
        replies, wall, rss, unsent = run_load(
            port, process.pid, todo, args.clients, args.max_seconds, reference
        )
        after = rss_mb(process.pid)
        final = send(port, Job("good", good(cloud, 0), 200, seed=0))
        final_ok = not check(final, reference)
    finally:
        process.terminate()
        process.wait(30)
    problems = [(r, check(r, reference)) for r in replies]
    failed = [(r, p) for r, p in problems if p]
    seconds = [r.seconds for r in replies]
    good_seconds = [r.seconds for r in replies if r.job.kind == "good"]
    kinds = Counter(
        (r.job.kind, r.status, (r.body or {}).get("error", {}).get("kind", "")) for r in replies
    )
    unanswered = sum(r.responses == 0 for r in replies)
    twice = sum(r.responses > 1 for r in replies)
    bad_sent = sum(r.job.status != 200 for r in replies)
    print(f"machine: {machine()}")
    print(
        f"{len(replies)} requests ({bad_sent} bad, {unsent} not sent within {args.max_seconds} s), "
        f"{args.clients} clients, {args.workers} workers, in {wall:.1f} s: "
        f"{len(replies) / wall:.1f} requests/s"
    )
    print(
        f"latency all  p50 {percentile(seconds, 50):.3f} s  p95 {percentile(seconds, 95):.3f} s"
        f"  p99 {percentile(seconds, 99):.3f} s"
    )
    print(
        f"latency good p50 {percentile(good_seconds, 50):.3f} s  "
        f"p95 {percentile(good_seconds, 95):.3f} s  p99 {percentile(good_seconds, 99):.3f} s"
    )
    print("answers by (kind sent, status, error kind):")
    for (kind, status, error), n in sorted(kinds.items(), key=str):
        print(f"  {kind:20s} {status}  {error or '-':12s} {n}")
    trace = ", ".join(f"{t:.0f}s {mb:.0f}" for t, mb in rss[:: max(1, len(rss) // 12)])
    print(f"RSS [MB] before {before:.0f}, after {after:.0f}; over time: {trace}")
    for reply, problem in failed[:10]:
        print(f"  FAILED {reply.job.kind}: {problem}")
    checks = {
        f">= 500 requests sent: {len(replies)}": len(replies) >= 500,
        f"none unanswered: {unanswered}": unanswered == 0,
        f"none answered twice: {twice}": twice == 0,
        f"every reply as expected: {len(failed)} not": not failed,
        f"RSS growth < 100 MB: {after - before:+.0f} MB": after - before < 100,
        "a good request answered correctly after": final_ok,
    }
    for what, ok in checks.items():
        print(f"{'PASS' if ok else 'FAIL'} {what}")
    return 0 if all(checks.values()) else 1


def shelf_request(seed: int) -> bytes:
    """rules/handover.grace on the built-in shelf (the shipped rules folder)."""
    request = {"rules": "handover.grace", "context": {"scene": "shelf"}, "seed": seed}
    return json.dumps(request).encode()


def compare(args: argparse.Namespace, rules: Path, cloud: dict) -> int:
    print(f"machine: {machine()}")
    make = shelf_request if args.shelf else partial(good, cloud)
    rules = ROOT / "rules" if args.shelf else rules
    print("requests: " + ("handover.grace on the shelf" if args.shelf else "the cup cloud"))
    rates = {}
    for workers in (1, 2):
        process, port = start_service(rules, workers)
        try:
            reference = warm_up(port, make, args.clients)
            todo = [Job("good", make(i % SEEDS), 200, seed=i % SEEDS) for i in range(args.requests)]
            replies, wall, _, _ = run_load(
                port, process.pid, todo, args.clients, args.max_seconds, reference
            )
        finally:
            process.terminate()
            process.wait(30)
        wrong = sum(bool(check(r, reference)) for r in replies)
        rates[workers] = len(replies) / wall
        median = statistics.median(r.seconds for r in replies)
        print(
            f"{workers} worker(s): {len(replies)} requests in {wall:.1f} s, "
            f"{rates[workers]:.2f} requests/s, median latency {median:.2f} s, {wrong} wrong"
        )
    print(f"2 workers / 1 worker: {rates[2] / rates[1]:.2f}x")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--requests", type=int, default=500)
    parser.add_argument("--clients", type=int, default=8)
    parser.add_argument("--bad", type=float, default=0.2, help="share of bad requests")
    parser.add_argument("--max-seconds", type=float, default=900.0)
    parser.add_argument("--compare-workers", action="store_true")
    parser.add_argument("--shelf", action="store_true", help="compare on handover.grace requests")
    args = parser.parse_args()
    cloud = cup_cloud()
    with tempfile.TemporaryDirectory() as folder:
        rules = Path(folder)
        (rules / "load.grace").write_text(RULES)
        return compare(args, rules, cloud) if args.compare_workers else mixed(args, rules, cloud)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONUNBUFFERED", "1")
    raise SystemExit(main())
