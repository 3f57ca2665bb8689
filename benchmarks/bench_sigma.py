"""GRaCE-OPT's perturbation Σ: constant vs annealed, on every target of the sweep's scenes.

For each (scene, object, seed) the scene is perceived once and each variant optimizes from the
same samples (S; E and C, R = 50, T = 10, K = 2), then its best 10 grasps are executed. Prints,
per run and variant, the top-10 mean U, their spread (RMS distance of the grasp positions from
their mean, a measure of how many distinct grasps the ten are) and the successes; then totals.
This is the measurement behind `anneal = 0.2` (gracelang/optim/methods.py, docs/experiments.md).

Run: python benchmarks/bench_sigma.py [--seeds 0-5] [--variant NAME=KEY:VALUE,...]
e.g. --variant constant=anneal:1 --variant annealed=anneal:0.2 --variant 3mm=sigma_translation:0.003
"""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine

import gracelang
from gracelang import sim
from gracelang.experiments.grid import SCENES, TOP

ROOT = Path(__file__).parents[1]
DEFAULT_VARIANTS = ("constant=anneal:1", "annealed=anneal:0.2")


def parse_variant(text: str) -> tuple[str, dict[str, float]]:
    """'name=key:value,key:value' → (name, {key: value})."""
    name, _, spec = text.partition("=")
    params = {}
    for item in filter(None, spec.split(",")):
        key, _, value = item.partition(":")
        params[key] = float(value)
    return name, params


def parse_seeds(text: str) -> list[int]:
    first, _, last = text.partition("-")
    return list(range(int(first), int(last or first) + 1))


def spread_mm(grasps: torch.Tensor) -> float:
    positions = grasps[:, :3, 3].numpy()
    return float(np.sqrt(((positions - positions.mean(0)) ** 2).sum(1).mean()) * 1000)


def run(world, hierarchy, target: str, seed: int, params: dict[str, float]):  # type: ignore
    context = sim.perceive(world, seed=seed, target=target).context(target)
    result = gracelang.optimize(hierarchy, context, seed=seed, **params)
    top = min(TOP, len(result))
    successes = sum(
        sim.execute_grasp(world, result.grasps[i].numpy(), target, seed=seed + i).success
        for i in range(top)
        if result.level_satisfied[i] >= 1
    )
    utility = float(np.mean(result.utility[:top]))
    return utility, spread_mm(result.grasps[:top]), successes, top


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rules", default=str(ROOT / "rules" / "sec.grace"))
    parser.add_argument("--seeds", default="0-5", help="a range, e.g. 0-5")
    parser.add_argument("--variant", action="append", help="NAME=KEY:VALUE,... (repeatable)")
    args = parser.parse_args()
    variants = dict(parse_variant(v) for v in (args.variant or DEFAULT_VARIANTS))
    hierarchy = gracelang.compile_file(args.rules)
    torch.set_num_threads(1)
    print(machine())
    totals: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for scene in SCENES:
        with sim.build_world(scene, seed=0) as world:
            for target in world.scene.targets:
                for seed in parse_seeds(args.seeds):
                    line = f"{scene}/{target} seed {seed}:"
                    for name, params in variants.items():
                        u, spread, ok, n = run(world, hierarchy, target, seed, params)
                        totals[name][0] += ok
                        totals[name][1] += n
                        line += f"  {name} U {u:.3f} spread {spread:4.1f} mm {ok:2d}/{n}"
                    print(line, flush=True)
    for name, (ok, n) in totals.items():
        print(f"{name}: {ok} of {n} executed grasps held ({variants[name]})")


if __name__ == "__main__":
    main()
