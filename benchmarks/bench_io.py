"""Reading (and writing) one million grasps with gracelang.io, as .npy and as ACRONYM HDF5.

Target: reading one million grasps from .npy or HDF5 takes ≤ 2 s. The read includes
the checks every reader makes (finite, rigid) and, for graspnet rows, the frame conversion.
Run: python benchmarks/bench_io.py [--grasps 1000000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine, median_seconds

from gracelang.io import GraspSet, read_grasps, write_grasps

CASES = (("matrix", "grasps.npy"), ("graspnet", "graspnet.npy"), ("acronym", "grasps.h5"))


def random_grasps(n: int) -> GraspSet:
    rng = np.random.default_rng(0)
    T = np.zeros((n, 4, 4))
    T[:, :3, :3] = Rotation.random(n, random_state=0).as_matrix()
    T[:, :3, 3] = rng.uniform(-1.0, 1.0, (n, 3))
    T[:, 3, 3] = 1.0
    return GraspSet(T, rng.uniform(0.0, 1.0, n), rng.uniform(0.0, 0.08, n))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grasps", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(machine())
    grasps = random_grasps(args.grasps)
    print(f"{args.grasps} grasps, median of {args.repeats} (after one untimed read):")
    with tempfile.TemporaryDirectory() as folder:
        for fmt, name in CASES:
            path = Path(folder) / name
            write = median_seconds(lambda p=path, f=fmt: write_grasps(p, grasps, f), 1)
            read = median_seconds(lambda p=path: read_grasps(p), args.repeats, warmup=True)
            size = path.stat().st_size / 2**20
            print(
                f"  {fmt:<9} {name:<13} {size:7.1f} MiB  write {write:6.2f} s  read {read:6.3f} s"
            )


if __name__ == "__main__":
    main()
