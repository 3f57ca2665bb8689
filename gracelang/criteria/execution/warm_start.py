"""Warm starts for IK: remember solved (target, q) pairs per context, seed new targets from them.

GRaCE-OPT's children sit next to their parents, so the solution of the nearest previously solved
target is an excellent initial guess: DLS then converges in two or three iterations. The store
lives in `Context.cache`.

Failures are remembered too, with the configuration that came closest. A target within
`FAILURE_RADIUS` of a remembered failure (and nearer to it than to any success) starts from that
configuration, is marked `hard`, and is not retried from other seeds: the optimizer's children
of an unreachable parent would otherwise each pay for eight restarts that fail again. This is
the one way the store can change a result (a reachable target right next to an unreachable one
may be reported unreached); everything else about it changes only how fast a solution is found.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from scipy.spatial import cKDTree

CACHE_KEY = "execution.reach/warm_start"
ROTATION_WEIGHT = 0.1  # [m/rad] how much a rotation difference counts in the neighbour search
FAILURE_RADIUS = 0.04  # [m ⊕ w·rad] a target this close to a remembered failure is `hard`
UNINDEXED = 1024  # entries searched by brute force before the KD-tree is rebuilt


def pose_features(T: torch.Tensor) -> np.ndarray:
    """(B, 12) features whose Euclidean distance ≈ ‖Δt‖ ⊕ w·∠ΔR (chordal rotation metric)."""
    T = T.detach()
    rot = T[:, :3, :3].reshape(-1, 9) * (ROTATION_WEIGHT / np.sqrt(2.0))
    return torch.cat((T[:, :3, 3], rot), 1).numpy()


@dataclass
class WarmStartStore:
    """The most recent `capacity` IK outcomes (solved or not), searchable by target pose."""

    capacity: int = 4096
    features: np.ndarray = field(default_factory=lambda: np.zeros((0, 12)))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 7)))
    solved: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    _tree: cKDTree | None = field(default=None, repr=False)  # over features[:_indexed]
    _indexed: int = field(default=0, repr=False)

    def __len__(self) -> int:
        return len(self.q)

    def seeds(
        self, T_base_target: torch.Tensor, fallback: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Initial guesses (B, n) and `hard` (B,): the nearest stored outcome's configuration
        (`fallback` (n,) when the store is empty); hard where that is a nearby failure."""
        q, near, solved = self.neighbours(T_base_target, fallback)
        return q, near & ~solved

    def neighbours(
        self, T_base_target: torch.Tensor, fallback: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """The nearest stored outcome of each target: its configuration (B, n) (`fallback` when
        the store is empty), whether it lies within FAILURE_RADIUS (B,), whether it was solved
        (B,)."""
        B = T_base_target.shape[0]
        if len(self) == 0:
            no = torch.zeros(B, dtype=torch.bool)
            return fallback.expand(B, -1).clone(), no, no.clone()
        distance, index = self._nearest(pose_features(T_base_target))
        near = torch.from_numpy(distance < FAILURE_RADIUS)
        return torch.from_numpy(self.q[index].copy()), near, torch.from_numpy(self.solved[index])

    def _nearest(self, features: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact nearest stored entry: a KD-tree over most entries, brute force over the newest.

        Rebuilding the tree after every batch cost more than the search; the newest entries
        (at most `UNINDEXED`) are compared directly instead.
        """
        if self._tree is None or len(self) - self._indexed > UNINDEXED:
            self._tree, self._indexed = cKDTree(self.features), len(self)
        distance, index = self._tree.query(features, k=1)
        recent = self.features[self._indexed :]
        if len(recent):  # torch: numpy's threaded BLAS took 40 times longer on this product
            d2 = torch.cdist(torch.from_numpy(features), torch.from_numpy(recent)).square_()
            d2_min, j_torch = d2.min(1)
            d, j = d2_min.sqrt_().numpy(), j_torch.numpy()
            closer = d < distance
            index = np.where(closer, self._indexed + j, index)
            distance = np.where(closer, d, distance)
        return distance, index

    def add(self, T_base_target: torch.Tensor, q: torch.Tensor, converged: torch.Tensor) -> None:
        """Remember every row and whether it converged, dropping the oldest beyond `capacity`."""
        feats = pose_features(T_base_target)
        self.features = np.concatenate((self.features, feats))
        self.q = np.concatenate((self.q, q.detach().numpy()))
        self.solved = np.concatenate((self.solved, converged.numpy()))
        if len(self) > self.capacity:  # dropping entries renumbers them: index afresh
            self.features, self.q, self.solved = (
                a[-self.capacity :] for a in (self.features, self.q, self.solved)
            )
            self._tree = None


def store_for(cache: dict, dof: int, key: str = CACHE_KEY) -> WarmStartStore:
    """The context's store under `key` (IK outcomes by default), created on first use."""
    store = cache.get(key)
    if not isinstance(store, WarmStartStore) or store.q.shape[1] != dof:
        store = WarmStartStore(q=np.zeros((0, dof)))
        cache[key] = store
    return store
