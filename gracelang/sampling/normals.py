"""Surface normals of a point cloud, for users whose sensor gives none."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def estimate_normals(points: np.ndarray, k: int = 16) -> np.ndarray:
    """(N, 3) unit normals by PCA of the k nearest neighbours, oriented away from the centroid.

    The orientation is a heuristic (right for convex-ish objects); perception that knows the
    camera should orient normals towards it instead.
    """
    points = np.asarray(points, dtype=np.float64)  # (N, 3) [m]
    k = max(3, min(k, len(points)))
    _, neighbours = cKDTree(points).query(points, k=k)
    local = points[neighbours] - points[neighbours].mean(axis=1, keepdims=True)  # (N, k, 3)
    _, _, vt = np.linalg.svd(local, full_matrices=False)
    normals = vt[:, -1, :]  # direction of least spread
    outward = points - points.mean(axis=0)
    normals *= np.where((normals * outward).sum(-1, keepdims=True) < 0, -1.0, 1.0)
    return normals / np.linalg.norm(normals, axis=-1, keepdims=True)
