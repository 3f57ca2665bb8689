"""Point-cloud helpers shared by simulated perception and real sensor clouds (numpy only)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

NORMAL_NEIGHBOURS = 12


def voxel_keep(points: np.ndarray, voxel: float) -> np.ndarray:
    """Indices of one point per occupied voxel (the first seen), in increasing order."""
    if len(points) == 0 or voxel <= 0:
        return np.arange(len(points))
    cells = np.floor(points / voxel).astype(np.int64)
    cells -= cells.min(axis=0)
    span = cells.max(axis=0) + 1
    keys = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]  # one int per voxel
    _, first = np.unique(keys, return_index=True)
    return np.sort(first)


def mesh_points(vertices: np.ndarray, faces: np.ndarray, spacing: float) -> np.ndarray:
    """Points on a triangle mesh's faces, about `spacing` [m] apart (a regular barycentric
    grid on each face, its corners included), so that a cloud's distances see the mesh."""
    tri = vertices[faces]  # (F, 3, 3)
    edge = np.linalg.norm(tri - np.roll(tri, 1, axis=1), axis=2).max(1)  # (F,) longest edge
    out = [vertices]
    for n in np.unique(np.ceil(edge / spacing).astype(int)):
        if n < 2:
            continue
        i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
        keep = i + j <= n
        w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], 1) / n  # (P, 3) barycentric
        faces_n = tri[np.ceil(edge / spacing).astype(int) == n]
        out.append(np.einsum("pk,fkd->fpd", w, faces_n).reshape(-1, 3))
    return np.concatenate(out)


def estimate_normals(
    points: np.ndarray, viewpoints: np.ndarray, k: int = NORMAL_NEIGHBOURS
) -> np.ndarray:
    """(N, 3) unit normals by PCA over k neighbours, flipped to face the camera that saw them."""
    n = len(points)
    if n < 3:
        return np.tile([0.0, 0.0, 1.0], (n, 1))
    _, idx = cKDTree(points).query(points, k=min(k, n))
    neighbours = points[idx]  # (N, k, 3)
    centred = neighbours - neighbours.mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", centred, centred)
    _, vectors = np.linalg.eigh(cov)  # ascending eigenvalues
    normals = vectors[:, :, 0]
    flip = np.einsum("ni,ni->n", normals, viewpoints - points) < 0
    normals[flip] *= -1
    return normals


def fit_plane(
    points: np.ndarray, threshold: float = 0.006, iterations: int = 300, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """The dominant plane by RANSAC: ((4,) [n, d] with n·x + d = 0, (N,) inlier mask).

    Hypotheses are drawn in one batch (no Python loop over them); the normal is refined by PCA
    of the inliers. Raises ValueError if fewer than 3 points are given.
    """
    n = len(points)
    if n < 3:
        raise ValueError("a plane needs at least 3 points")
    rng = np.random.default_rng(seed)
    sample = points[rng.integers(0, n, size=(iterations, 3))]  # (I, 3, 3)
    normals = np.cross(sample[:, 1] - sample[:, 0], sample[:, 2] - sample[:, 0])
    length = np.linalg.norm(normals, axis=1)
    good = length > 1e-9
    normals, sample = normals[good] / length[good, None], sample[good]
    offsets = -np.einsum("ij,ij->i", normals, sample[:, 0])  # (I,)
    probe = points[rng.choice(n, size=min(n, 5000), replace=False)]
    scores = (np.abs(probe @ normals.T + offsets) < threshold).sum(axis=0)
    best = int(np.argmax(scores))
    inliers = np.abs(points @ normals[best] + offsets[best]) < threshold
    centre = points[inliers].mean(axis=0)
    _, _, vt = np.linalg.svd(points[inliers] - centre, full_matrices=False)
    normal = vt[-1]
    inliers = np.abs((points - centre) @ normal) < threshold
    return np.append(normal, -normal @ centre), inliers


def clusters(points: np.ndarray, radius: float = 0.01) -> np.ndarray:
    """(N,) cluster index of each point: connected components of the `radius` neighbour graph."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")  # (E, 2)
    n = len(points)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[1]
