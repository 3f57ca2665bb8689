"""Deadlines through the service: handover requests on the shelf with a 0.5 s budget.

    python benchmarks/bench_service_deadline.py [--deadline 0.5] [--seeds 10] [--repeats 2]
                                                [--first-seed 0] [--each]

Serves `rules/` in this process (`gracelang.service`, in-process HTTP server on a free
loopback port) and asks through `gracelang.client` for rules/handover.grace on the built-in
shelf: once untimed (perceives the scene, compiles, loads the backends), then for each seed
the full run (no deadline) and `--repeats` runs with `--deadline`, timed on the client side
(the round trip: request, optimization, answer). Reported: the deadline runs' latency p50 /
p95 / max, the iterations they ran, and their best grasp's U against the full run's of the
same seed; a deadline request refused (the first scoring did not fit) counts as one that
missed both. Targets (issue figure): p95 ≤ deadline + 50 ms, best U within 10 % of the full
run's.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import threading
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang.cli.common import one_torch_thread
from gracelang.client import GraspClient, ServiceError
from gracelang.service import GraspService, make_server

ROOT = Path(__file__).parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--deadline", type=float, default=0.5)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument(
        "--first-seed", type=int, default=0, help="seeds from here (the tuned ones are 0-9)"
    )
    parser.add_argument("--each", action="store_true", help="print every deadline request")
    args = parser.parse_args()
    one_torch_thread()
    server = make_server(GraspService(ROOT / "rules"), "127.0.0.1", 0)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    client = GraspClient(f"http://127.0.0.1:{server.server_address[1]}", timeout=300)
    ask = {"rules": "handover.grace", "scene": "shelf"}
    client.grasps(**ask, seed=0)  # warm: scene, rules, backends
    latencies, ratios, iterations, full_seconds, first, refused = [], [], [], [], [], 0
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    for seed in seeds:
        start = time.perf_counter()
        full = client.grasps(**ask, seed=seed)
        full_seconds.append(time.perf_counter() - start)
        first.append(full["timings"]["sampling"] + full["timings"]["pool"])
        best = max(full["utility"])
        for _ in range(args.repeats):
            start = time.perf_counter()
            try:
                timed = client.grasps(**ask, seed=seed, deadline=args.deadline)
            except ServiceError as e:
                if e.kind != "deadline":
                    raise
                latencies.append(time.perf_counter() - start)
                refused += 1
                continue
            latencies.append(time.perf_counter() - start)
            iterations.append(timed["iterations"])
            ratios.append(abs(max(timed["utility"]) - best) / abs(best))
            if args.each:
                print(
                    f"seed {seed}: {latencies[-1]:.3f} s, {timed['iterations']} iterations, "
                    f"pool {timed['timings']['sampling'] + timed['timings']['pool']:.3f} s, "
                    f"best U {max(timed['utility']):.3f} ({100 * ratios[-1]:.1f} % below "
                    f"{best:.3f})",
                    flush=True,
                )
    server.shutdown()
    p95 = float(np.percentile(latencies, 95))
    within = sum(r <= 0.10 for r in ratios)
    ratios = ratios or [float("nan")]
    iterations = iterations or [0]
    print(f"machine: {machine()}")
    print(
        f"handover.grace on the shelf, seeds {seeds[0]}-{seeds[-1]}: full run median "
        f"{statistics.median(full_seconds):.2f} s, steps {full['iterations']}; its sampling "
        f"and first scoring (what a deadline must cover) median {statistics.median(first):.3f} s"
    )
    print(
        f"deadline {args.deadline} s, {len(latencies)} requests: latency p50 "
        f"{statistics.median(latencies):.3f} s, p95 {p95:.3f} s, max {max(latencies):.3f} s; "
        f"iterations ran: median {statistics.median(iterations):g}, "
        f"min {min(iterations)}, max {max(iterations)}; {refused} refused (422 deadline: "
        "the first scoring did not fit)"
    )
    print(
        f"best U vs the full run's: mean {100 * statistics.mean(ratios):.1f} % off, max "
        f"{100 * max(ratios):.1f} %, {within} of {len(latencies)} within 10 %"
    )
    print(f"{'PASS' if p95 <= args.deadline + 0.05 else 'FAIL'} p95 <= deadline + 50 ms")
    print(f"{'PASS' if within == len(latencies) else 'FAIL'} best U within 10 % of the full run's")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
