"""Firm success beside success on the executed top grasps of runs, and why a success is not firm.

    python benchmarks/bench_firm.py                     # handover on shelf, diner, box, bowl
    python benchmarks/bench_firm.py --rules rules/sec.grace \
        --scenes gen-shelf:500-504 gen-table:500-504 gen-box:500-504
    python benchmarks/bench_firm.py --floating 10   # the stability dataset's labels instead

Each scene is one run of the main job (`gracec RULES --scene S --seed 0`, top 10 executed, no
pictures). Prints a table of successes and firm successes per scene, then every success that is
not firm with its rise, rotation and slip in the hand (gracelang.sim.grip) and what fails.
`--floating N` labels the first N training objects of the shipped weights' dataset (seed 0,
40 grasps each) in the floating hand and counts the held and the firm labels per object kind.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _runs import add_run_arguments, run_on_scene

from gracelang.experiments.scenesets import expand_scenes
from gracelang.sim.grip import Grip


def run_scene(rules: Path, scene: str, top: int, seed: int, out: Path):
    return run_on_scene(rules, scene, top, seed, out).report


def describe(g) -> str:
    if g.rotation is None:
        return "not measured"
    grip = Grip(g.rise, g.rotation, g.slip)
    rise = "–" if g.rise is None else f"{g.rise:.0%}"
    fails = ", ".join(grip.failures()) or "firm"
    return f"rise {rise}, {math.degrees(g.rotation):.1f}°, {g.slip * 100:.2f} cm: {fails}"


def floating(count: int) -> None:
    from gracelang.training.label import ChunkSpec, make_chunk

    kinds: dict[str, list[int]] = {}
    for i in range(count):
        chunk = make_chunk(ChunkSpec(0, "train", i, 40, 2048))
        counts = kinds.setdefault(str(chunk["kind"]), [0, 0, 0])
        counts[0] += len(chunk["labels"])
        counts[1] += int(chunk["held"].sum())
        counts[2] += int((chunk["labels"] == 1).sum())
    print("| kind | grasps | held | firm |\n|---|---|---|---|")
    total = [sum(counts[j] for counts in kinds.values()) for j in range(3)]
    for kind, (n, held, firm) in [*kinds.items(), ("all", total)]:
        print(f"| {kind} | {n} | {held} | {firm} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_run_arguments(parser, "rules/handover.grace")
    parser.add_argument("--all", action="store_true", help="list the firm successes too")
    parser.add_argument("--floating", type=int, default=0, help="label N dataset objects instead")
    args = parser.parse_args()
    if args.floating:
        floating(args.floating)
        return
    rows, notes = [], []
    with tempfile.TemporaryDirectory(prefix="bench_firm_") as tmp:
        for scene in expand_scenes(args.scenes):
            start = time.perf_counter()
            report = run_scene(args.rules, scene, args.top, args.seed, Path(tmp))
            seconds = time.perf_counter() - start
            rows.append(
                (scene, report.target, len(report.executed), report.successes,
                 report.firm_successes, seconds)
            )  # fmt: skip
            for g in report.executed:
                if g.success and (args.all or not g.firm):
                    notes.append(f"{scene} #{g.rank}: {describe(g)}")
            print(f"{scene}: done in {seconds:.0f} s", flush=True)
    print(f"\n{args.rules}, seed {args.seed}, top {args.top}\n")
    print("| scene | target | executed | success | firm | run [s] |")
    print("|---|---|---|---|---|---|")
    for scene, target, n, s, f, sec in rows:
        print(f"| {scene} | {target} | {n} | {s} | {f} | {sec:.0f} |")
    total = [sum(r[i] for r in rows) for i in (2, 3, 4)]
    print(f"| all | | {total[0]} | {total[1]} | {total[2]} | |")
    which = "every success" if args.all else "successes that are not firm"
    print(f"\n{which} (rise, rotation, slip in the hand):")
    for line in notes or ["none"]:
        print(f"  {line}")


if __name__ == "__main__":
    main()
