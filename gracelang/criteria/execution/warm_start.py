"""Warm starts for IK: remember solved (target, q) pairs per context, seed new targets from them.

GRaCE-OPT's children sit next to their parents, so the solution of the nearest previously solved
target is an excellent initial guess: DLS then converges in two or three iterations. The store
lives in `Context.cache`; it changes how fast a solution is found, not whether one exists (rows
that fail from a warm start are retried from the ready pose and from seeded random poses).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from scipy.spatial import cKDTree

CACHE_KEY = "execution.reach/warm_start"
ROTATION_WEIGHT = 0.1  # [m/rad] how much a rotation difference counts in the neighbour search


def pose_features(T: torch.Tensor) -> np.ndarray:
    """(B, 12) features whose Euclidean distance ≈ ‖Δt‖ ⊕ w·∠ΔR (chordal rotation metric)."""
    T = T.detach()
    rot = T[:, :3, :3].reshape(-1, 9) * (ROTATION_WEIGHT / np.sqrt(2.0))
    return torch.cat((T[:, :3, 3], rot), 1).numpy()


@dataclass
class WarmStartStore:
    """The most recent `capacity` converged solutions, searchable by target pose."""

    capacity: int = 4096
    features: np.ndarray = field(default_factory=lambda: np.zeros((0, 12)))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 7)))
    _tree: cKDTree | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.q)

    def seeds(self, T_base_target: torch.Tensor, fallback: torch.Tensor) -> torch.Tensor:
        """Initial guesses (B, n): the nearest stored solution, or `fallback` (n,) when empty."""
        B = T_base_target.shape[0]
        if len(self) == 0:
            return fallback.expand(B, -1).clone()
        if self._tree is None:
            self._tree = cKDTree(self.features)
        _, index = self._tree.query(pose_features(T_base_target), k=1, workers=-1)
        return torch.from_numpy(self.q[index].copy())

    def add(self, T_base_target: torch.Tensor, q: torch.Tensor, converged: torch.Tensor) -> None:
        """Remember the converged rows, dropping the oldest beyond `capacity`."""
        keep = converged.numpy()
        if not keep.any():
            return
        feats = pose_features(T_base_target)[keep]
        self.features = np.concatenate((self.features, feats))[-self.capacity :]
        self.q = np.concatenate((self.q, q.detach().numpy()[keep]))[-self.capacity :]
        self._tree = None


def store_for(cache: dict, dof: int) -> WarmStartStore:
    """The context's store, created on first use."""
    store = cache.get(CACHE_KEY)
    if not isinstance(store, WarmStartStore) or store.q.shape[1] != dof:
        store = WarmStartStore(q=np.zeros((0, dof)))
        cache[CACHE_KEY] = store
    return store
