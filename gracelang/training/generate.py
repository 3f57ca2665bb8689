"""Generate (or resume) the stability dataset: one .npz chunk per object instance.

    python -m gracelang.training.generate data/stability --train 400 \
        --heldout 60 --grasps 40 --workers 2 --seed 0 [--label firm|held] [--robot NAME|FILE] \
        [--engine pybullet|mujoco]

`--label firm` (the default) labels a grasp 1 when the floating hand holds it firmly (no 15°
turn or 1 cm slide in the grip, gracelang.sim.grip); `--label held` when it holds it at all,
the labelling behind the shipped weights. `--robot` labels with that robot's gripper (a
shipped name or a description file; the Panda's hand by default). `--engine mujoco` runs the
floating hand in MuJoCo (`pip install 'gracelang[mujoco]'`) instead of PyBullet.

A chunk is written atomically (temporary file, then rename) as soon as it is labelled, so an
interrupted run loses at most the chunks in flight; rerunning the same command skips the chunks
already on disk. `manifest.json` records the seed and every parameter, and a rerun with different
parameters into the same folder is refused.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import time
from pathlib import Path

import numpy as np

from gracelang.training import grasps as grasp_module
from gracelang.training import objects as object_module
from gracelang.training.label import DEFAULT_ENGINE, ENGINES, LABELS, ChunkSpec, make_chunk

LABELLERS = {
    "held": "gracelang.sim.floating.FloatingHand (close, then shake)",
    "firm": "gracelang.sim.floating.FloatingHand (close, then shake; firm: turned < 15°, "
    "slid < 1 cm in the grip)",
}


def chunk_path(folder: Path, spec: ChunkSpec) -> Path:
    return folder / f"{spec.split}_{spec.index:05d}.npz"


def write_chunk(folder: Path, spec: ChunkSpec) -> tuple[str, int, int]:
    """Label one chunk and write it atomically; returns (split, grasps, successes).

    A chunk whose simulation raises is tried once more, then left out (a rerun retries it).
    """
    try:
        arrays = make_chunk(spec)
    except Exception:  # e.g. the simulator's temporary folder vanished under it
        try:
            arrays = make_chunk(spec)
        except Exception as e:
            print(f"chunk {spec.split} {spec.index} failed twice ({e}); rerun to retry", flush=True)
            return spec.split, 0, 0
    final = chunk_path(folder, spec)
    tmp = final.with_suffix(f".tmp{os.getpid()}.npz")
    np.savez_compressed(tmp, allow_pickle=False, **arrays)
    os.replace(tmp, final)
    return spec.split, len(arrays["labels"]), int((arrays["labels"] == 1).sum())


def manifest(args: argparse.Namespace) -> dict:
    """Everything that determines the dataset: the seed, the sizes and the generator constants."""
    return {
        "seed": args.seed,
        "train": args.train,
        "heldout": args.heldout,
        "grasps": args.grasps,
        "cloud_points": args.cloud_points,
        "train_kinds": list(object_module.TRAIN_KINDS),
        "heldout_kinds": list(object_module.HELDOUT_KINDS),
        "scale_range": list(object_module.SCALE_RANGE),
        "proportion_range": list(object_module.PROPORTION_RANGE),
        "depth_range": list(grasp_module.DEPTH_RANGE),
        "perturb_translation": grasp_module.PERTURB_TRANSLATION,
        "perturb_rotation": grasp_module.PERTURB_ROTATION,
        "labeller": LABELLERS[args.label],
        **robot_entries(args.robot),
        # the default engine's manifests name none (they predate the choice)
        **({} if args.engine == DEFAULT_ENGINE else {"engine": args.engine}),
    }


def robot_entries(robot: str) -> dict:
    """The manifest's gripper (its robot's name and the gripper part's hash); none for the
    default hand, whose manifests predate the choice."""
    if not robot:
        return {}
    from gracelang.robots import file_hash, resolve_robot

    described = resolve_robot(robot)
    return {"robot": described.name, "gripper": file_hash(described, "gripper")}


def check_manifest(folder: Path, wanted: dict) -> None:
    path = folder / "manifest.json"
    if path.exists():
        found = json.loads(path.read_text())
        if found != wanted:
            diff = sorted(k for k in set(found) | set(wanted) if found.get(k) != wanted.get(k))
            sys.exit(f"{folder} holds a dataset made with other parameters ({', '.join(diff)})")
    else:
        path.write_text(json.dumps(wanted, indent=2) + "\n")


def pending(folder: Path, args: argparse.Namespace) -> list[ChunkSpec]:
    specs = [
        ChunkSpec(
            args.seed,
            split,
            i,
            args.grasps,
            args.cloud_points,
            args.label,
            args.robot,
            args.engine,
        )
        for split, count in (("heldout", args.heldout), ("train", args.train))
        for i in range(count)
    ]
    return [s for s in specs if not chunk_path(folder, s).exists()]


def run(args: argparse.Namespace) -> None:
    folder = Path(args.folder)
    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob("*.tmp*.npz"):  # left by an interrupted run
        stale.unlink()
    check_manifest(folder, manifest(args))
    todo = pending(folder, args)
    total = args.train + args.heldout
    print(f"{total - len(todo)} of {total} chunks already labelled; {len(todo)} to go", flush=True)
    start, done, grasps, held = time.perf_counter(), 0, 0, 0
    work = [(folder, spec) for spec in todo]
    pool = multiprocessing.get_context("spawn").Pool(args.workers) if args.workers > 0 else None
    results = pool.imap_unordered(_star, work) if pool else map(_star, work)
    try:
        for _, n, s in results:
            done, grasps, held = done + 1, grasps + n, held + s
            rate = grasps / (time.perf_counter() - start)
            eta = (len(todo) - done) * args.grasps / max(rate, 1e-9)
            print(
                f"[{done}/{len(todo)}] {grasps} grasps labelled, {held / max(grasps, 1):.0%} held, "
                f"{rate:.1f} grasps/s, eta {eta / 60:.1f} min",
                flush=True,
            )
    finally:
        if pool is not None:
            pool.terminate()


def _star(item: tuple[Path, ChunkSpec]) -> tuple[str, int, int]:
    return write_chunk(*item)


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("folder", help="output folder of chunks (created; resumed if it exists)")
    p.add_argument("--train", type=int, default=400, help="training object instances")
    p.add_argument("--heldout", type=int, default=60, help="held-out-kind object instances")
    p.add_argument("--grasps", type=int, default=40, help="grasps labelled per instance")
    p.add_argument("--cloud-points", type=int, default=2048, help="cloud points per instance")
    p.add_argument("--workers", type=int, default=2, help="labelling processes (0: in this one)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    p.add_argument(
        "--label",
        choices=LABELS,
        default=LABELS[0],
        help="1 for a firm success (default) or for any held grasp (the shipped weights')",
    )
    p.add_argument(
        "--robot", default="", help="label with this robot's gripper (default: the Panda hand)"
    )
    p.add_argument(
        "--engine",
        choices=ENGINES,
        default=DEFAULT_ENGINE,
        help="the floating hand's physics engine (mujoco: pip install 'gracelang[mujoco]')",
    )
    return p.parse_args(argv)


if __name__ == "__main__":
    run(parse())
