"""Own mesh objects: `gracec rules/sec.grace --scene FILE` on shapes not from the library.

    python benchmarks/bench_own_objects.py [--set eval|tuning] [--count 20] [--rules FILE]
                                           [--lying]

Each object is a trimesh shape (gracelang.scenes.mesh_shapes) written to an OBJ file with a
scene file that puts it on a table in front of the robot; the run is the CLI's job in-process
(perceive, optimize, execute the top 10). Prints the top-10 success per object and overall.

Object sets (never mixed): `tuning` = seeds 0-4 of every shape, the only ones looked at while
fixing failures; `eval` = object i is shape i with seed 100 + i (i = 0..count-1), the reported
figure. The yaw on the table comes from the same seed. `--lying` takes only the thin shapes
lying on their side (`mesh_shapes.lying_indices()`: rods, capsules, a marker, a lying bottle, bars):
`tuning` = their seeds 0-4, `eval` = object j is lying shape j (cycling) with seed 100 + j.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from gracelang.runner import Display, RunRequest, run_job
from gracelang.scenes.mesh_shapes import GENERATORS, lying_indices, make_shape, write_shape_scene

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

ROOT = Path(__file__).resolve().parents[1]


def objects(which: str, count: int, lying: bool = False) -> list[tuple[int, int]]:
    """(shape index, seed) pairs of a set (of the lying thin shapes only, with `lying`)."""
    shapes = lying_indices() if lying else tuple(range(len(GENERATORS)))
    if which == "eval":
        return [(shapes[j % len(shapes)], 100 + j) for j in range(count)]
    return [(i, s) for s in range(5) for i in shapes][:count]


def run_one(index: int, seed: int, rules: Path, folder: Path) -> tuple[str, int, int, int, str]:
    """(shape name, successes, firm successes, executed, note) of one scene run."""
    shape = make_shape(index, seed)
    yaw = float(np.random.default_rng(seed).uniform(-np.pi, np.pi))
    scene = write_shape_scene(shape, folder / f"{shape.name}_{seed}", yaw=round(yaw, 3))
    request = RunRequest(rules=rules, scene=str(scene), out=folder / "run", render=False)
    report = run_job(request, Display(quiet=True)).report
    done = report.executed
    note = report.no_grasp_reason or ",".join(sorted({e.category for e in done if not e.success}))
    firm = sum(e.success and bool(e.firm) for e in done)
    return shape.name, sum(e.success for e in done), firm, len(done), note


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
    parser.add_argument("--lying", action="store_true", help="only the lying thin shapes")
    parser.add_argument("--build-timing", action="store_true", help="only time scene builds")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    if args.build_timing:
        with tempfile.TemporaryDirectory(prefix="bench_own_") as tmp:
            build_timing(Path(tmp))
        return
    which = f"{args.set}{' (lying thin shapes)' if args.lying else ''}"
    print(f"set {which}, rules {args.rules.name}, top-10 executed per object")
    total_ok = total_firm = total = 0
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="bench_own_") as tmp:
        for index, seed in objects(args.set, args.count, args.lying):
            name, ok, firm, n, note = run_one(index, seed, args.rules, Path(tmp))
            total_ok, total_firm, total = total_ok + ok, total_firm + firm, total + 10
            print(
                f"{name:>14} seed {seed:>3}: {ok:>2}/10, firm {firm:>2} ({n} executed) {note}",
                flush=True,
            )
    rate = total_ok / max(total, 1)
    seconds = time.perf_counter() - start
    firm_rate = total_firm / max(total, 1)
    print(
        f"overall: {total_ok}/{total} = {rate:.1%} top-10 success, "
        f"{total_firm}/{total} = {firm_rate:.1%} firm ({seconds:.0f} s)"
    )


if __name__ == "__main__":
    main()
