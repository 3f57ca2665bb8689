"""Collision-free joint-space motion: a checked straight line, else a small RRT-Connect.

`is_free(q)` is the only link to the simulator, so the planner is plain numpy and seeded.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

FreeFn = Callable[[np.ndarray], bool]
STEP = 0.025  # [rad] largest joint change between two collision checks


def segment_free(a: np.ndarray, b: np.ndarray, is_free: FreeFn, step: float = STEP) -> bool:
    """True if every configuration on the straight segment a→b (every `step` rad) is free."""
    n = max(1, int(np.ceil(np.abs(b - a).max() / step)))
    return all(is_free(a + (b - a) * (k / n)) for k in range(1, n + 1))


def _extend(
    tree: list[np.ndarray], parents: list[int], target: np.ndarray, is_free: FreeFn, reach: float
) -> int | None:
    """Grow `tree` from its nearest node towards `target` by at most `reach`; new index or None."""
    nodes = np.asarray(tree)
    i = int(np.linalg.norm(nodes - target, axis=1).argmin())
    delta = target - tree[i]
    dist = np.linalg.norm(delta)
    new = target if dist <= reach else tree[i] + delta * (reach / dist)
    if not segment_free(tree[i], new, is_free):
        return None
    tree.append(new)
    parents.append(i)
    return len(tree) - 1


def _path(tree: list[np.ndarray], parents: list[int], i: int) -> list[np.ndarray]:
    out = []
    while i >= 0:
        out.append(tree[i])
        i = parents[i]
    return out


def _shortcut(
    path: list[np.ndarray], is_free: FreeFn, rng: np.random.Generator, tries: int = 30
) -> list[np.ndarray]:
    for _ in range(tries):
        if len(path) < 3:
            break
        i, j = sorted(rng.choice(len(path), size=2, replace=False))
        if j - i > 1 and segment_free(path[i], path[j], is_free):
            path = path[: i + 1] + path[j:]
    return path


def plan(
    q_start: np.ndarray,
    q_goal: np.ndarray,
    is_free: FreeFn,
    lower: np.ndarray,
    upper: np.ndarray,
    rng: np.random.Generator,
    iterations: int = 300,
    reach: float = 0.4,
) -> list[np.ndarray] | None:
    """Waypoints from start to goal with free straight segments between them, or None."""
    if segment_free(q_start, q_goal, is_free):
        return [q_start, q_goal]
    trees = ([q_start], [q_goal])
    parents: tuple[list[int], list[int]] = ([-1], [-1])
    for k in range(iterations):
        a, b = (0, 1) if k % 2 == 0 else (1, 0)
        sample = rng.uniform(lower, upper)
        i = _extend(trees[a], parents[a], sample, is_free, reach)
        if i is None:
            continue
        j = _extend(trees[b], parents[b], trees[a][i], is_free, reach)
        while j is not None and not np.allclose(trees[b][j], trees[a][i]):
            j = _extend(trees[b], parents[b], trees[a][i], is_free, reach)
        if j is not None:
            half_a = _path(trees[a], parents[a], i)[::-1]
            half_b = _path(trees[b], parents[b], j)[1:]
            path = half_a + half_b if a == 0 else (half_a + half_b)[::-1]
            return _shortcut(path, is_free, rng)
    return None
