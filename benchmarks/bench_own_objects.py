"""Own mesh objects: `gracec rules/sec.grace --scene FILE` on shapes not from the library.

    python benchmarks/bench_own_objects.py [--set eval|tuning] [--count 20] [--rules FILE]

Each object is a trimesh shape (gracelang.scenes.mesh_shapes) written to an OBJ file with a
scene file that puts it on a table in front of the robot; the run is the CLI's job in-process
(perceive, optimize, execute the top 10). Prints the top-10 success per object and overall.

Object sets (never mixed): `tuning` = seeds 0-4 of every shape, the only ones looked at while
fixing failures; `eval` = object i is shape i with seed 100 + i (i = 0..count-1), the reported
figure. The yaw on the table comes from the same seed.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gracelang.runner import Display, RunRequest, run_job
from gracelang.scenes.mesh_shapes import GENERATORS, make_shape, write_shape_scene

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

ROOT = Path(__file__).resolve().parents[1]


def objects(which: str, count: int) -> list[tuple[int, int]]:
    """(shape index, seed) pairs of a set."""
    if which == "eval":
        return [(i, 100 + i) for i in range(count)]
    return [(i, s) for s in range(5) for i in range(len(GENERATORS))][:count]


def run_one(index: int, seed: int, rules: Path, folder: Path) -> tuple[str, int, int, str]:
    """(shape name, successes, executed, note) of one scene run."""
    shape = make_shape(index, seed)
    yaw = float(np.random.default_rng(seed).uniform(-np.pi, np.pi))
    scene = write_shape_scene(shape, folder / f"{shape.name}_{seed}", yaw=round(yaw, 3))
    request = RunRequest(rules=rules, scene=str(scene), out=folder / "run", render=False)
    report = run_job(request, Display(quiet=True)).report
    done = report.executed
    note = report.no_grasp_reason or ",".join(sorted({e.category for e in done if not e.success}))
    return shape.name, sum(e.success for e in done), len(done), note


def build_timing(folder: Path) -> None:
    """Wall and CPU seconds of building the mug scene: cold cache, then from the cache."""
    import os

    from gracelang.sim import build_world
    from gracelang.sim.decompose import CACHE_ENV, mesh_model

    os.environ[CACHE_ENV] = str(folder / "cache")  # an empty cache: the first build decomposes
    scene = write_shape_scene(make_shape(6, 0), folder / "timing")
    for label in ("first build (VHACD)", "second build (cached)"):
        mesh_model.cache_clear()  # a new process would have no in-memory copy either
        wall, cpu = time.perf_counter(), time.process_time()
        build_world(scene).close()
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        print(f"mug scene, {label}: {wall:.2f} s wall, {cpu:.2f} s CPU")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", choices=("eval", "tuning"), default="eval")
    parser.add_argument("--count", type=int, default=20)
    parser.add_argument("--rules", type=Path, default=ROOT / "rules" / "sec.grace")
    parser.add_argument("--build-timing", action="store_true", help="only time scene builds")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    if args.build_timing:
        with tempfile.TemporaryDirectory(prefix="bench_own_") as tmp:
            build_timing(Path(tmp))
        return
    print(f"set {args.set}, rules {args.rules.name}, top-10 executed per object")
    total_ok = total = 0
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench_own_") as tmp:
        for index, seed in objects(args.set, args.count):
            name, ok, n, note = run_one(index, seed, args.rules, Path(tmp))
            total_ok, total = total_ok + ok, total + 10
            print(f"{name:>14} seed {seed:>3}: {ok:>2}/10 ({n} executed) {note}", flush=True)
    rate = total_ok / max(total, 1)
    seconds = time.perf_counter() - start
    print(f"overall: {total_ok}/{total} = {rate:.1%} top-10 success ({seconds:.0f} s)")


if __name__ == "__main__":
    main()
