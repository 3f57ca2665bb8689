"""Compile time of the shipped rules files, and U/L throughput on a batch of given logits.

Targets: under 20 ms per file after import; over 1 million grasps per second.
Run: python benchmarks/bench_compile.py [--repeats 20] [--batch 10000]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine, median_seconds

import gracelang

ROOT = Path(__file__).parents[1]


def bench_compile(repeats: int) -> None:
    gracelang.compile_file(ROOT / "rules/handover.grace")  # import and build the parser once
    print(f"compile (median of {repeats}, after import):")
    for path in sorted((ROOT / "rules").glob("*.grace")):
        seconds = median_seconds(lambda p=path: gracelang.compile_file(p), repeats)
        print(f"  {path.name:<22} {seconds * 1e3:7.2f} ms")


def bench_utility(batch: int, repeats: int) -> None:
    h = gracelang.compile_file(ROOT / "rules/handover.grace")
    logits = (
        torch.randn(
            batch, len(h.criteria), dtype=torch.float64, generator=torch.Generator().manual_seed(0)
        )
        * 5
    )

    def utility_and_bound() -> None:
        ev = h.evaluate_logits(logits)
        ev.utility, ev.lower_bound  # noqa: B018  (computed on access)

    def with_gradient() -> None:
        x = logits.clone().requires_grad_(True)
        ev = h.evaluate_logits(x)
        (ev.utility.sum() + ev.lower_bound.sum()).backward()

    for label, fn in (("U and L", utility_and_bound), ("U and L + backward", with_gradient)):
        seconds = median_seconds(fn, repeats)
        print(
            f"{label:<20} batch {batch}: {seconds * 1e3:7.3f} ms, "
            f"{batch / seconds / 1e6:6.2f} M grasps/s"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--batch", type=int, default=10_000)
    parser.add_argument("--threads", type=int, default=1, help="torch intra-op threads")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    print(f"machine: {machine()}")
    bench_compile(args.repeats)
    bench_utility(args.batch, args.repeats)


if __name__ == "__main__":
    main()
