"""Intent benchmark: the sentence reader's accuracy on the phrasing sets, and the region
criterion's speed.

    python -m benchmarks.bench_intent              # parser (default reader)
    python -m benchmarks.bench_intent --embedding  # also the optional learned matcher

Prints, per phrasing set and reader: accuracy by category (use / handover / unsupported /
unclear), exact accuracy (category, object and the other task asked for), the confusion
matrix and the sentences it got wrong; then the median time of `intention.region` for a batch.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
import tomllib
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

from gracelang.context import Context
from gracelang.criteria.intention import RegionIntention
from gracelang.intent import Intent, read_intent

SETS = Path(__file__).resolve().parents[1] / "tests" / "intent"
LABELS = ("use", "handover", "unsupported", "unclear")


def label(intent: Intent) -> str:
    return intent.task if intent.task is not None else intent.status


def evaluate(name: str, reader: Callable[[str], Intent]) -> None:
    cases = tomllib.loads((SETS / name).read_text())["phrase"]
    confusion = {e: dict.fromkeys(LABELS, 0) for e in LABELS}
    exact, wrong, seconds = 0, [], []
    for case in cases:
        start = time.perf_counter()
        intent = reader(case["text"])
        seconds.append(time.perf_counter() - start)
        confusion[case["expect"]][label(intent)] += 1
        ok = (
            label(intent) == case["expect"]
            and intent.object == case.get("object")
            and intent.asks == case.get("asks", intent.asks)
        )
        exact += ok
        if not ok:
            wrong.append(
                f"    {case['text']!r}: expected {case['expect']} {case.get('object')}"
                f" {case.get('asks') or ''}, read {label(intent)} {intent.object}"
                f" {intent.asks or ''} ({intent.reason})"
            )
    by_category = sum(confusion[e][e] for e in LABELS)
    n = len(cases)
    print(
        f"  {name}: {n} phrasings; category accuracy {by_category / n:.1%} "
        f"({by_category}/{n}); exact accuracy {exact / n:.1%} ({exact}/{n}); "
        f"median {statistics.median(seconds) * 1e3:.2f} ms/sentence"
    )
    print("    expected \\ read  " + " ".join(f"{lab:>11}" for lab in LABELS))
    for e in LABELS:
        print(f"    {e:>16}  " + " ".join(f"{confusion[e][r]:>11}" for r in LABELS))
    for line in wrong:
        print(line)


def bench_region(batch: int = 500, points: int = 2000, repeats: int = 7) -> None:
    rng = np.random.default_rng(0)
    cloud = rng.uniform(-0.05, 0.05, (points, 3))
    labels = (cloud[:, 1] > 0).astype(int)
    ctx = Context.from_arrays(
        cloud, part_labels=labels, part_names=("handle", "blade"), object_kind="knife"
    )
    T = torch.eye(4, dtype=torch.float64).repeat(batch, 1, 1)
    T[:, :3, 3] = torch.as_tensor(rng.uniform(-0.1, 0.1, (batch, 3)))
    crit = RegionIntention(task="handover")
    times = []
    for _ in range(repeats):
        Tg = T.clone().requires_grad_(True)
        start = time.perf_counter()
        crit.logits(Tg, ctx).sum().backward()
        times.append(time.perf_counter() - start)
    print(
        f"  intention.region forward+backward, B={batch} grasps, N={points} points: "
        f"median {statistics.median(times) * 1e3:.1f} ms over {repeats} repeats"
    )


def plot_region(path: str) -> None:
    """p along a stick (handle y < 0, blade y > 0) for use and handover, and p against height."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rng = np.random.default_rng(0)
    cloud = np.column_stack(
        [
            rng.uniform(-0.0075, 0.0075, 600),
            rng.uniform(-0.1, 0.1, 600),
            rng.uniform(-0.0075, 0.0075, 600),
        ]
    )
    ctx = Context.from_arrays(
        cloud,
        part_labels=(cloud[:, 1] > 0).astype(int),
        part_names=("handle", "blade"),
        object_kind="knife",
    )
    z_box = 0.0584 + 0.0538 / 2  # contact box centre along the approach axis [m]

    def grasps(y: np.ndarray, lift: np.ndarray) -> torch.Tensor:
        T = np.tile(np.diag([1.0, -1.0, -1.0, 1.0]), (len(y), 1, 1))  # approach straight down
        T[:, 1, 3], T[:, 2, 3] = y, z_box + lift
        return torch.as_tensor(T)

    ys = np.linspace(-0.12, 0.12, 241)
    heights = np.linspace(0.0, 0.08, 161)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    for task in ("use", "handover"):
        crit = RegionIntention(task=task)
        p = torch.sigmoid(crit.logits(grasps(ys, np.zeros_like(ys)), ctx)).numpy()
        left.plot(ys * 100, p, label=task)
    left.axvspan(-10, 0, color="tab:brown", alpha=0.15, label="handle")
    left.axvspan(0, 10, color="tab:gray", alpha=0.15, label="blade")
    left.set(xlabel="grasp position along the knife y [cm]", ylabel="p", title="slide along")
    left.legend()
    gap = heights - 0.0075 - 0.0538 / 2  # box bottom above the knife's top [m]
    for radius in (0.03, 0.05):
        crit = RegionIntention(task="use", radius=radius)
        p = torch.sigmoid(crit.logits(grasps(np.full_like(heights, -0.05), heights), ctx))
        right.plot(gap * 100, p.numpy(), label=f"radius {radius * 100:.0f} cm")
    right.set(
        xlabel="gap between contact region and cloud [cm]",
        ylabel="p",
        title="lift off the handle (use)",
    )
    right.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"  wrote {path}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--embedding", action="store_true", help="also the learned matcher")
    parser.add_argument("--plot", metavar="PNG", help="also draw p along a synthetic knife")
    args = parser.parse_args(argv)
    print(
        f"machine: {platform.machine()} {platform.processor() or ''} {os.cpu_count()} cpus, "
        f"Python {platform.python_version()}, torch {torch.__version__}"
    )
    readers: list[tuple[str, Callable[[str], Intent]]] = [("parser", read_intent)]
    if args.embedding:
        from gracelang.intent.embedding import EmbeddingIntentReader

        readers.append(("embedding", EmbeddingIntentReader().read))
    for name, reader in readers:
        print(f"reader: {name}")
        for phrasing_set in ("phrasings.toml", "phrasings_heldout.toml"):
            evaluate(phrasing_set, reader)
    bench_region()
    if args.plot:
        plot_region(args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
