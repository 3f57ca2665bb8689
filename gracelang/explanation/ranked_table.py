"""The table `gracec rank` prints: ranked grasps, their probabilities and what fails first."""

from __future__ import annotations

import numpy as np

from gracelang.optim.result import OptimizationResult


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
    labels = [ranked.evaluation.probability_label(k) for k in range(len(names))]
    header = ["rank", "file #", "U", *labels, "levels", "fails", "outcome"]
    probs = ranked.raw_probabilities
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
    head = result.evaluation.with_logits(result.evaluation.logits[:n])
    return OptimizationResult(result.method, result.params, result.grasps[:n], head, head, ())
