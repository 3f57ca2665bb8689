"""Small synthetic scenes for the collision tests: a shelf as boxes and as a surface cloud."""

from __future__ import annotations

import numpy as np
import torch

from gracelang.geometry import se3

SHELF_FRONT = 0.5  # [m] x of the shelf's open front


def shelf_boxes() -> list[tuple[np.ndarray, np.ndarray]]:
    """(centre, half extents) of three boards, a back wall and two sides (1.0 × 0.4 × 0.8 m)."""
    width, depth, height, th = 1.0, 0.4, 0.8, 0.02
    x0 = SHELF_FRONT + depth / 2
    boxes = [((x0, 0.0, z), (depth / 2, width / 2, th / 2)) for z in (0.2, 0.6, 1.0)]
    boxes.append(((x0 + depth / 2, 0.0, 0.6), (th / 2, width / 2, height / 2)))
    boxes += [((x0, s * width / 2, 0.6), (depth / 2, th / 2, height / 2)) for s in (-1, 1)]
    return [(np.array(c, dtype=float), np.array(h, dtype=float)) for c, h in boxes]


def _box_surface(center: np.ndarray, half: np.ndarray, n: int, rng) -> np.ndarray:
    face = rng.integers(0, 6, n)
    u = rng.uniform(-1.0, 1.0, (n, 3))
    u[np.arange(n), face // 2] = np.where(face % 2, 1.0, -1.0)
    return center + u * half


def shelf_cloud(n: int = 20000, seed: int = 0) -> np.ndarray:
    """n points (n, 3) [m] spread over the shelf's surfaces, proportional to area."""
    rng = np.random.default_rng(seed)
    boxes = shelf_boxes()
    area = np.array([h[0] * h[1] + h[1] * h[2] + h[0] * h[2] for _, h in boxes])
    counts = rng.multinomial(n, area / area.sum())
    return np.concatenate(
        [_box_surface(c, h, k, rng) for (c, h), k in zip(boxes, counts, strict=True)]
    )


def grasps_near_object(
    n: int, seed: int = 0, center=(0.65, 0.0, 0.68), spread: float = 0.03
) -> torch.Tensor:
    """n grasps (n, 4, 4) approaching an object on the middle board from the front (+x)."""
    gen = torch.Generator().manual_seed(seed)
    T = torch.eye(4, dtype=torch.float64).repeat(n, 1, 1)
    T[:, :3, :3] = torch.tensor([[0.0, 0, 1], [1, 0, 0], [0, 1, 0]])  # approach z = world +x
    T[:, :3, 3] = torch.tensor(center) - torch.tensor([0.10, 0.0, 0.0])
    scale = torch.tensor([spread] * 3 + [0.3] * 3, dtype=torch.float64)
    return se3.perturb(T, torch.randn(n, 6, generator=gen, dtype=torch.float64) * scale)
