"""Execution outcomes of one checkout against another's, on the same grasps and seeds.

    python benchmarks/bench_motion.py run OUT.json [--per-target 8] [--motion tracked]
    python benchmarks/bench_motion.py compare A.json B.json

`run` executes, on every built-in scene's targets that have reference grasps, the reference
grasp and perturbed copies of it (turned about the approach by up to ±40°, moved up to ±1 cm
along the closing axis and the approach; drawn from a fixed seed), trial seed k for the k-th
grasp, and writes each outcome's category, detail and planning time. Run it with each
checkout's `gracelang` first on the path (PYTHONPATH=CHECKOUT) to compare two executors;
`compare` prints success per target side by side and the trials whose category differs.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np


def perturbed(T: np.ndarray, rng: np.random.Generator, count: int) -> list[np.ndarray]:
    """T itself, then count - 1 copies turned about its z and moved along its x and z."""
    out = [T]
    for _ in range(count - 1):
        angle = rng.uniform(-np.radians(40), np.radians(40))
        c, s = np.cos(angle), np.sin(angle)
        D = np.eye(4)
        D[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
        D[:3, 3] = [rng.uniform(-0.01, 0.01), 0.0, rng.uniform(-0.01, 0.01)]
        out.append(T @ D)
    return out


def run(out: Path, per_target: int, motion: str | None) -> None:
    import gracelang
    from gracelang.sim import build_world, execute_grasp, reference_grasps
    from gracelang.sim.handgrasps import REFERENCE_GRASPS

    rows = []
    for scene in sorted({s for s, _ in REFERENCE_GRASPS}):
        with build_world(scene, seed=0) as world:
            for s, target in sorted(REFERENCE_GRASPS):
                if s != scene:
                    continue
                rng = np.random.default_rng(0)
                T0 = reference_grasps(scene, target, world.object_pose(target))[0]
                for k, T in enumerate(perturbed(T0, rng, per_target)):
                    extra = {"motion": motion} if motion else {}  # a checkout that has it
                    o = execute_grasp(world, T, target, seed=k, **extra)
                    rows.append(
                        {
                            "scene": scene,
                            "target": target,
                            "k": k,
                            "category": o.category,
                            "detail": o.detail,
                            "plan_s": o.timings.get("plan", 0.0),
                            "total_s": o.timings.get("total", 0.0),
                        }
                    )
                    print(scene, target, k, o.category, o.detail[:70], flush=True)
    out.write_text(json.dumps({"gracelang": gracelang.__file__, "trials": rows}, indent=1))


def compare(a_path: Path, b_path: Path) -> None:
    a, b = (json.loads(p.read_text())["trials"] for p in (a_path, b_path))
    keyed = {(r["scene"], r["target"], r["k"]): r for r in b}
    targets = sorted({(r["scene"], r["target"]) for r in a})
    print(f"| target | {a_path.stem} | {b_path.stem} |\n|---|---|---|")
    total = [0, 0, 0]
    for scene, target in targets:
        ra = [r for r in a if (r["scene"], r["target"]) == (scene, target)]
        sa = sum(r["category"] == "success" for r in ra)
        sb = sum(keyed[(scene, target, r["k"])]["category"] == "success" for r in ra)
        total[0] += sa
        total[1] += sb
        total[2] += len(ra)
        print(f"| {scene}/{target} | {sa}/{len(ra)} | {sb}/{len(ra)} |")
    print(f"| all | {total[0]}/{total[2]} | {total[1]}/{total[2]} |")
    for side, rows in ((a_path.stem, a), (b_path.stem, b)):
        plans = [r["plan_s"] for r in rows if r["plan_s"] > 0]
        totals = [r["total_s"] for r in rows]
        print(
            f"{side}: plan median {statistics.median(plans):.3f} s, "
            f"trial median {statistics.median(totals):.3f} s"
        )
    for r in a:
        other = keyed[(r["scene"], r["target"], r["k"])]
        if other["category"] != r["category"]:
            print(f"- {r['scene']}/{r['target']} #{r['k']}: {r['category']} ({r['detail']})")
            print(f"  -> {other['category']} ({other['detail']})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run")
    p.add_argument("out", type=Path)
    p.add_argument("--per-target", type=int, default=8)
    p.add_argument("--motion", help="execute_grasp's motion (kinematic, tracked)")
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = parser.parse_args()
    if args.command == "run":
        run(args.out, args.per_target, args.motion)
    else:
        compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
