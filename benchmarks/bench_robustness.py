"""Firm success of the chosen grasps, and of the same grasps perturbed by ±1 cm and ±15°.

    python benchmarks/bench_robustness.py                 # handover on shelf, diner, box, bowl
    python benchmarks/bench_robustness.py --rules rules/sec.grace \
        --scenes gen-shelf:500-502 gen-table:500-502 --draws 4

Each scene is one run of the main job (`gracec RULES --scene S --seed 0`, top 10 executed, no
pictures): its executed grasps are the unperturbed figure. Each of them is then executed again
(PyBullet, the arm, from the same reset scene) `--draws` times, moved by `--shift` [m] in a
direction drawn uniformly on the sphere and turned about its approach axis by an angle drawn
uniformly in ±`--turn` [°]: a centimetre of perception error and a misjudged yaw. Prints per
scene the success and firm success of both, then the perturbed grasps that failed, by outcome
category. The draws are seeded (`--seed`), so a rerun executes the same perturbations.

`--engines` judges the same grasps, unperturbed and perturbed, again by the floating hand of
each engine (PyBullet and MuJoCo, gracelang.runner.engines_judge: the target object alone,
not the arm in the scene, which MuJoCo does not model) and prints their firm success beside
the arm's.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from _runs import add_run_arguments, run_on_scene

from gracelang import sim
from gracelang.experiments.scenesets import expand_scenes
from gracelang.runner.engines_judge import judge_in_engines
from gracelang.sim.execute import execute_grasp


def perturbations(count: int, shift: float, turn: float, rng: np.random.Generator) -> np.ndarray:
    """(count, 4, 4) transforms in the grasp frame: a move of `shift` [m] in a uniform direction,
    then a turn about +z (the approach) uniform in ±`turn` [rad]."""
    direction = rng.normal(size=(count, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    angle = rng.uniform(-turn, turn, count)
    out = np.tile(np.eye(4), (count, 1, 1))
    c, s = np.cos(angle), np.sin(angle)
    out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = c, -s, s, c
    out[:, :3, 3] = shift * direction
    return out


def run_scene(args: argparse.Namespace, scene: str, out: Path) -> tuple[list, list, str, dict]:
    """The executed grasps' (T_world_grasp, outcome) unperturbed and perturbed, the target, and
    with `--engines` each engine's floating-hand firm count on both ({engine: (plain, moved)})."""
    run = run_on_scene(args.rules, scene, args.top, args.seed, out)
    report = run.report
    if run.result is None or not report.executed:
        return [], [], report.target, {}
    grasps = run.result.grasps.detach().numpy()
    chosen = [(grasps[g.rank - 1], g) for g in report.executed]
    rng = np.random.default_rng(args.seed)
    moved, moved_grasps = [], []
    with sim.build_world(scene) as world:
        for k, (T, _) in enumerate(chosen):
            for j, dT in enumerate(perturbations(args.draws, args.shift, args.turn, rng)):
                outcome = execute_grasp(world, T @ dT, report.target, seed=k * args.draws + j)
                moved.append(outcome)
                moved_grasps.append(T @ dT)
    engines: dict[str, tuple[int, int]] = {}
    if args.engines and run.T_world_target is not None:
        plain = [T for T, _ in chosen]
        judged = judge_in_engines(scene, report.target, run.T_world_target, plain + moved_grasps)
        for e, engine in enumerate(judged[0].engines if judged else ()):
            firm = [bool(j.outcomes[e].firm) for j in judged]
            engines[engine] = (sum(firm[: len(plain)]), sum(firm[len(plain) :]))
    return chosen, moved, report.target, engines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_run_arguments(parser, "rules/handover.grace")
    parser.add_argument("--draws", type=int, default=4, help="perturbations per grasp")
    parser.add_argument("--shift", type=float, default=0.01, help="[m] the move's length")
    parser.add_argument("--turn", type=float, default=15.0, help="[deg] the largest turn")
    parser.add_argument(
        "--engines", action="store_true", help="judge them by each engine's floating hand too"
    )
    args = parser.parse_args()
    args.turn = math.radians(args.turn)
    rows, failures, by_engine = [], Counter(), Counter()
    with tempfile.TemporaryDirectory(prefix="bench_robustness_") as tmp:
        for scene in expand_scenes(args.scenes):
            start = time.perf_counter()
            chosen, moved, target, engines = run_scene(args, scene, Path(tmp))
            for engine, (plain_firm, moved_firm) in engines.items():
                by_engine[engine, "plain"] += plain_firm
                by_engine[engine, "moved"] += moved_firm
            plain = [g for _, g in chosen]
            rows.append(
                (scene, target, len(plain), sum(g.success for g in plain),
                 sum(bool(g.firm) for g in plain), len(moved),
                 sum(o.success for o in moved), sum(o.firm for o in moved))
            )  # fmt: skip
            failures.update(f"{o.category}: {o.detail.split(':')[0]}" for o in moved if not o.firm)
            print(f"{scene}: done in {time.perf_counter() - start:.0f} s", flush=True)
    print(
        f"\n{args.rules}, seed {args.seed}, top {args.top}; perturbed {args.draws} times each "
        f"by {args.shift * 100:g} cm and up to {math.degrees(args.turn):g}° about the approach\n"
    )
    print("| scene | target | executed | success | firm | perturbed | success | firm |")
    print("|---|---|---|---|---|---|---|---|")
    for scene, target, *counts in rows:
        print(f"| {scene} | {target} | " + " | ".join(str(c) for c in counts) + " |")
    total = [sum(r[i] for r in rows) for i in range(2, 8)]
    print("| all | | " + " | ".join(str(c) for c in total) + " |")
    if total[0] and total[3]:
        print(f"\nfirm: {total[2] / total[0]:.1%} unperturbed, {total[5] / total[3]:.1%} perturbed")
    for engine in dict.fromkeys(e for e, _ in by_engine):
        plain, moved = by_engine[engine, "plain"], by_engine[engine, "moved"]
        print(
            f"floating hand, {engine}: firm {plain}/{total[0]} = {plain / max(total[0], 1):.1%} "
            f"unperturbed, {moved}/{total[3]} = {moved / max(total[3], 1):.1%} perturbed"
        )
    print("\nperturbed grasps not firm, by outcome:")
    for what, n in failures.most_common():
        print(f"  {n:4d}  {what}")
    if not failures:
        print("  none")


if __name__ == "__main__":
    main()
