"""How often criteria hold together on sampled grasps: the cheap test of a conflict scene.

An ordering of priorities only matters where a grasp must give up one criterion for another.
On `n` antipodal samples per target we count, for each criterion, the share that satisfies it
(p > 0.5) and, for each pair, the share that satisfies both and the correlation (phi) of the two
indicators. A pair conflicts when both are common but rarely together: P(a and b) well below
min(P(a), P(b)) and a negative phi. No optimization and no execution, so a layout can be
iterated in seconds rather than with sweeps.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import torch

from gracelang.compiler import compile_file
from gracelang.errors import GraceRuntimeError
from gracelang.sampling import AntipodalSampler


@dataclass(frozen=True)
class PairStat:
    a: str
    b: str
    p_both: float  # share of samples satisfying a and b
    phi: float  # correlation of the indicators a > 0.5, b > 0.5 (nan if one is constant)


@dataclass(frozen=True)
class ConflictMeasure:
    scene: str
    target: str
    seed: int
    samples: int  # grasps drawn (the sampler may return fewer)
    p: dict[str, float]  # criterion -> share of samples with p > 0.5
    pairs: tuple[PairStat, ...]

    def line(self) -> str:
        """One line: P of each criterion, then P(both) and phi of each pair."""
        singles = "  ".join(f"P({k}) {v:.2f}" for k, v in self.p.items())
        both = "  ".join(
            f"P({s.a} and {s.b}) {s.p_both:.2f} (phi {s.phi:+.2f})" for s in self.pairs
        )
        return f"{self.scene}/{self.target} seed {self.seed} n {self.samples}: {singles}  {both}"


def measure_conflict(
    rules: str | Path,
    scene: str | Path,
    target: str | None = None,
    samples: int = 2000,
    seed: int = 0,
    chunk: int = 500,
) -> ConflictMeasure:
    """Sample `samples` grasps on `target` in `scene` (seed `seed`) and count the criteria."""
    from gracelang import sim
    from gracelang.runner.display import Display
    from gracelang.runner.stages import perceive_scene

    hierarchy = compile_file(rules)
    world_scene = sim.load_scene(scene)
    name = target or world_scene.target
    with sim.build_world(world_scene, seed=seed) as world:
        context = perceive_scene(Display(quiet=True), world, name, seed).context
    if context.object is None:
        raise GraceRuntimeError(f"'{name}' was not seen in {world_scene.name}: no cloud to sample")
    hierarchy = hierarchy.specialize(context)
    grasps = AntipodalSampler().sample(context.object, samples, seed)
    logits = torch.cat([hierarchy.logits(g, context) for g in grasps.split(chunk)])
    held = (logits > 0).double()  # (n, C): p > 0.5
    criteria = hierarchy.spec.criterion_names
    p = {c: float(held[:, k].mean()) for k, c in enumerate(criteria)}
    pairs = tuple(
        PairStat(
            criteria[i],
            criteria[j],
            float((held[:, i] * held[:, j]).mean()),
            _phi(held[:, i], held[:, j]),
        )
        for i, j in itertools.combinations(range(len(criteria)), 2)
    )
    return ConflictMeasure(world_scene.name, name, seed, len(grasps), p, pairs)


def _phi(x: torch.Tensor, y: torch.Tensor) -> float:
    sx, sy = x.std(), y.std()
    if sx == 0 or sy == 0:
        return float("nan")
    return float(((x - x.mean()) * (y - y.mean())).mean() / (sx * sy) * len(x) / (len(x) - 1))
