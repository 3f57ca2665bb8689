"""One result type for GRaCE-OPT and every baseline."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.schema.params import ParamValue


@dataclass(frozen=True)
class IterationStats:
    """The kept population after one outer iteration (0 = the initial samples)."""

    iteration: int
    best_utility: float
    mean_utility: float
    sigma_translation: float = 0.0
    sigma_rotation: float = 0.0


@dataclass(frozen=True)
class OptimizationResult:
    """Grasps ranked, best first, with what the hierarchy says of each: sorted by utility, or
    with `top_spacing` > 0 (grace, es) the grasps that far apart first (`optim.spacing`)."""

    method: str
    params: Mapping[str, ParamValue]
    grasps: torch.Tensor  # (R, 4, 4) float64, world frame
    evaluation: Evaluation  # of `grasps`, same order
    initial: Evaluation  # of the sampler's grasps, before optimizing
    history: tuple[IterationStats, ...]
    timings: dict[str, float] = field(default_factory=dict)  # [s] per stage
    evaluations: int = 0  # grasps passed through the criteria, all calls summed
    initial_grasps: torch.Tensor | None = None  # (P, 4, 4) what `initial` evaluates
    iterations: int = 0  # outer iterations (gradient steps for `gradient`) that ran
    deadline_cut: bool = False  # `deadline` stopped the pool's growth or the iterations early

    @property
    def utility(self) -> np.ndarray:
        return self.evaluation.utility.detach().numpy()

    @property
    def probabilities(self) -> dict[str, np.ndarray]:
        return {k: v.detach().numpy() for k, v in self.evaluation.probabilities.items()}

    @property
    def raw_probabilities(self) -> dict[str, np.ndarray]:
        """p of each ranked criterion as its backend gives it (what U is made of)."""
        return {k: v.detach().numpy() for k, v in self.evaluation.raw_probabilities.items()}

    @property
    def level_satisfied(self) -> np.ndarray:
        return self.evaluation.level_satisfied.numpy()

    def __len__(self) -> int:
        return len(self.grasps)

    def save_npz(self, path: str | Path) -> Path:
        """transforms (R,4,4), utility, expected_rank, level_satisfied, p_<criterion> each."""
        path = Path(path)
        arrays: dict[str, Any] = {
            "transforms": self.grasps.detach().numpy(),
            "utility": self.utility,
            "expected_rank": -self.utility,
            "level_satisfied": self.level_satisfied,
            "criteria": np.array(self.evaluation.criteria),
        }
        arrays.update({f"p_{k}": v for k, v in self.probabilities.items()})
        np.savez_compressed(path, **arrays)
        return path
