"""Do criteria conflict on a scene? P of each criterion and of each pair on sampled grasps.

The measurement behind the conflict scenes (`conflict_reach`, `conflict_tool`; docs/experiments.md):
on `--samples` antipodal grasps per target and seed, the share satisfying each criterion, each
pair and the pair's correlation. Cheap (no optimization, no execution): iterate layouts with it.

Run: python benchmarks/measure_conflict.py SCENE [--rules rules/sec.grace] [--seeds 10 11 12]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine
from conflict import measure_conflict

from gracelang.scenes import load_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--rules", default="rules/sec.grace")
    parser.add_argument("--objects", nargs="*", help="default: the scene's targets")
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--seeds", type=int, nargs="*", default=[0])
    args = parser.parse_args()
    print(machine())
    targets = args.objects or list(load_scene(args.scene).targets)
    for target in targets:
        for seed in args.seeds:
            start = time.perf_counter()
            m = measure_conflict(args.rules, args.scene, target, args.samples, seed)
            print(f"{m.line()}  ({time.perf_counter() - start:.0f} s)", flush=True)


if __name__ == "__main__":
    main()
