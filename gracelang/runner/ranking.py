"""Ranking given grasps under a hierarchy, and the table `gracec rank` prints."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from gracelang.compiler.evaluation import Evaluation
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.context import Context
from gracelang.optim.result import OptimizationResult

CHUNK = 1024  # grasps per criteria call: bounds the memory of the distance computations


@dataclass(frozen=True)
class Ranking:
    """Given grasps under a hierarchy, as results so that saving and executing treat them alike."""

    ranked: OptimizationResult  # by U, best first (stable: ties keep the file's order)
    in_file: OptimizationResult  # in the file's order
    order: np.ndarray  # (N,) the file position of each ranked grasp


def rank_grasps(hierarchy: Hierarchy, T_world_grasp: np.ndarray, context: Context) -> Ranking:
    """Evaluate (N, 4, 4) grasps in chunks of CHUNK and sort them by U."""
    T = torch.from_numpy(np.ascontiguousarray(T_world_grasp, dtype=np.float64))
    with torch.no_grad():
        logits = torch.cat(
            [hierarchy.logits(T[i : i + CHUNK], context) for i in range(0, len(T), CHUNK)]
        )
    in_file = hierarchy.evaluate_logits(logits)
    order = torch.sort(in_file.utility, descending=True, stable=True).indices
    ranked = hierarchy.evaluate_logits(logits[order])
    n = len(T)
    return Ranking(
        OptimizationResult("rank", {}, T[order], ranked, in_file, (), {}, n),
        OptimizationResult("file", {}, T, in_file, in_file, (), {}, n),
        order.numpy(),
    )


def first_failing(result: OptimizationResult) -> list[str]:
    """Per grasp, the criterion that fails first: in the first level that does not hold
    (P_i ≤ 0.5), the criterion with the lowest p; "-" when every level holds."""
    evaluation = result.evaluation
    levels = result.level_satisfied
    p = evaluation.probability_matrix.detach().numpy()
    level_of = np.asarray(evaluation.level_of)
    names = []
    for i, level in enumerate(levels):  # rows of a printed table: a few dozen at most
        if level >= evaluation.n_levels:
            names.append("-")
            continue
        members = np.flatnonzero(level_of == level)
        names.append(evaluation.criteria[members[np.argmin(p[i, members])]])
    return names


def ranked_table(
    ranked: OptimizationResult,
    order: np.ndarray | None,
    rows: int,
    outcomes: dict[int, str] | None = None,
) -> str:
    """The best `rows` grasps: rank, file position (`order`; "-" for refined grasps), U, p per
    criterion, levels held, the first criterion that fails, and the outcome by rank if any."""
    shown = min(rows, len(ranked))
    head = _head(ranked, shown)
    names = list(ranked.evaluation.criteria)
    header = ["rank", "file #", "U"] + [f"p({n})" for n in names] + ["levels", "fails", "outcome"]
    probs = ranked.probabilities
    fails = first_failing(head)
    table = [header]
    for i in range(shown):
        table.append(
            [str(i + 1), "-" if order is None else str(int(order[i]) + 1)]
            + [f"{ranked.utility[i]:.4f}"]
            + [f"{probs[n][i]:.3f}" for n in names]
            + [str(int(ranked.level_satisfied[i])), fails[i], (outcomes or {}).get(i + 1, "-")]
        )
    widths = [max(len(row[c]) for row in table) for c in range(len(header))]
    return "\n".join(
        "  ".join(cell.rjust(w) for cell, w in zip(row, widths, strict=True)) for row in table
    )


def _head(result: OptimizationResult, n: int) -> OptimizationResult:
    """The first n grasps of a result (their evaluation recomputed from the logits)."""
    evaluation = result.evaluation
    head = Evaluation(
        evaluation.criteria,
        evaluation.logits[:n],
        evaluation.level_of,
        evaluation.n_levels,
        evaluation.weighting,
    )
    return OptimizationResult(result.method, result.params, result.grasps[:n], head, head, ())
