"""`gracec rank` on a poor grasp set: the file's order vs re-ranked by U vs refined (GRaCE-OPT).

The poor set is what a grasp generator without our criteria might give: the antipodal
sampler's grasps on the perceived target, each moved by 2 cm in a random direction and turned
by 20° about a random axis through its TCP, written as GraspGen's isaac_grasp YAML (all with
confidence 1, in the sampler's order). Each variant then runs the real command, which builds
the scene, perceives it and executes its top K grasps with the Panda:

    gracec rank RULES --grasps FILE --scene S --execute --keep-order   # the file's order
    gracec rank RULES --grasps FILE --scene S --execute                # re-ranked by U
    gracec rank RULES --grasps FILE --scene S --execute --refine       # GRaCE-OPT from them

Target: more successes re-ranked than in the file's order, and more again refined.
Run: python benchmarks/bench_rank.py [--scene shelf] [--seeds 0] [--grasps 200] [--top 10]
"""

from __future__ import annotations

import argparse
import io
import json
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

from gracelang import sim
from gracelang.cli import main
from gracelang.geometry.gripper import TCP_OFFSET
from gracelang.io import write_grasps
from gracelang.sampling import AntipodalSampler

ROOT = Path(__file__).parents[1]
VARIANTS = {"file order": ["--keep-order"], "re-ranked": [], "refined": ["--refine"]}


def poor_grasps(scene: str, n: int, seed: int, shift: float, turn: float) -> np.ndarray:
    """(n, 4, 4) sampler grasps on the scene's target, each shifted by `shift` [m] and turned by
    `turn` [rad] about its TCP, both in random directions."""
    with sim.build_world(scene, seed=seed) as world:
        target = world.scene.target
        context = sim.perceive(world, seed=seed, target=target).context(target)
    T = AntipodalSampler().sample(context.object, n, seed).numpy()
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=(n, 3))
    turn_R = Rotation.from_rotvec(turn * axis / np.linalg.norm(axis, axis=1, keepdims=True))
    move = rng.normal(size=(n, 3))
    move *= shift / np.linalg.norm(move, axis=1, keepdims=True)
    tcp = T[:, :3, 3] + TCP_OFFSET * T[:, :3, 2]
    R = np.einsum("nij,njk->nik", turn_R.as_matrix(), T[:, :3, :3])  # turned in the world
    out = T.copy()
    out[:, :3, :3] = R
    out[:, :3, 3] = tcp + move - TCP_OFFSET * R[:, :, 2]
    return out


def run_variant(rules: Path, grasps: Path, scene: str, seed: int, top: int, flags: list[str],
                out: Path) -> tuple[int, int, str]:  # fmt: skip
    argv = ["rank", str(rules), "--grasps", str(grasps), "--scene", scene, "--seed", str(seed),
            "--top", str(top), "--execute", "--out", str(out), *flags]  # fmt: skip
    stdout, stderr = io.StringIO(), io.StringIO()
    code = main(argv, stdout, stderr)
    if code != 0:
        raise SystemExit(f"gracec {' '.join(argv)} failed ({code}):\n{stderr.getvalue()}")
    report = json.loads((out / "report.json").read_text())
    return report["summary"]["successes"], len(report["executed"]), " ".join(["gracec", *argv])


def main_() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", default=str(ROOT / "rules/sec.grace"))
    parser.add_argument("--scene", default="shelf")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--grasps", type=int, default=200, help="grasps in the poor file")
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--shift", type=float, default=0.02, help="[m]")
    parser.add_argument("--turn", type=float, default=20.0, help="[deg]")
    parser.add_argument("--out", help="keep the files and run folders here")
    args = parser.parse_args()
    print(machine())
    folder = Path(args.out or tempfile.mkdtemp(prefix="bench_rank-"))
    folder.mkdir(parents=True, exist_ok=True)
    totals = dict.fromkeys(VARIANTS, 0)
    for seed in args.seeds:
        T = poor_grasps(args.scene, args.grasps, seed, args.shift, np.radians(args.turn))
        path = write_grasps(folder / f"poor-{args.scene}-{seed}.yaml", T, "graspgen")
        for label, flags in VARIANTS.items():
            out = folder / f"{args.scene}-{seed}-{label.replace(' ', '-')}"
            wins, ran, command = run_variant(
                Path(args.rules), path, args.scene, seed, args.top, flags, out
            )
            totals[label] += wins
            print(f"seed {seed} {label:<10}: {wins} of {args.top} succeeded ({ran} executed)")
            print(f"  {command}")
    n = args.top * len(args.seeds)
    print(f"{args.scene}, {args.grasps} grasps moved {args.shift * 100:g} cm / {args.turn:g}°:")
    for label, wins in totals.items():
        print(f"  {label:<10} {wins} of {n}")
    print(f"files and run folders: {folder}")


if __name__ == "__main__":
    main_()
