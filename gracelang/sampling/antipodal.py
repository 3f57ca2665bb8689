"""A heuristic antipodal sampler: pairs of opposing surface points the fingers can straddle.

For a random surface point p1 with outward normal n1, the closing axis points into the object
(-n1); the first point p2 along that ray (within a thin cylinder) whose normal points along the
axis is the opposite contact. Grasps close on the midpoint of p1, p2 with approach directions
spun around the closing axis, at a depth that puts the contacts between the finger pads; those
whose palm or fingers would sit inside the object are dropped. Everything is batched in torch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from gracelang.context import ObjectCloud
from gracelang.geometry import gripper
from gracelang.sampling.base import SamplingError
from gracelang.sampling.normals import estimate_normals

SCREEN_STRIDE = 8  # the coarse collision pass of `_hand_clear` uses every 8th object point


@dataclass(frozen=True)
class AntipodalSampler:
    """Antipodal grasps on an object cloud (see module doc). Lengths in m, angles in rad."""

    max_width: float = gripper.MAX_OPENING - 0.008  # widest object span the hand takes
    min_width: float = 0.002
    ray_radius: float = 0.004  # radius of the cylinder that finds p2
    cone: float = math.radians(25.0)  # how far n2 may deviate from the closing axis
    approaches: int = 8  # approach directions per contact pair
    depth: tuple[float, float] = (0.092, 0.104)  # hand base to contact midpoint, along +z
    max_points: int = 2048  # object points used (a seeded subsample)
    rounds: int = 6  # candidate rounds (doubling) before giving up on reaching n

    def sample(self, cloud: ObjectCloud, n: int, seed: int) -> torch.Tensor:
        """Up to `n` grasps (n', 4, 4) float64 in the world frame; raises SamplingError if none."""
        gen = torch.Generator().manual_seed(seed)
        points, normals = self._cloud(cloud, gen)
        found: list[torch.Tensor] = []
        m = max(4 * n // self.approaches, 16)
        for _ in range(self.rounds):  # wide or sparse objects: twice the candidates each round
            found.append(self._candidates(points, normals, m, gen))
            if sum(len(f) for f in found) >= n:
                break
            m *= 2
        grasps = torch.cat(found)
        if len(grasps) == 0:
            raise SamplingError(
                f"no antipodal grasp found on the object cloud ({len(points)} points); it may be "
                f"wider than {self.max_width * 100:.1f} cm everywhere or too sparse",
                tried=n,
            )
        keep = torch.randperm(len(grasps), generator=gen)[:n]
        return grasps[keep]

    def _cloud(self, cloud: ObjectCloud, gen: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
        normals = cloud.normals if cloud.normals is not None else estimate_normals(cloud.points)
        points = torch.as_tensor(cloud.points)  # (N, 3) [m]
        normals = torch.as_tensor(np.asarray(normals, dtype=np.float64))
        if len(points) > self.max_points:
            pick = torch.randperm(len(points), generator=gen)[: self.max_points]
            points, normals = points[pick], normals[pick]
        return points, torch.nn.functional.normalize(normals, dim=-1)

    def _candidates(
        self, points: torch.Tensor, normals: torch.Tensor, m: int, gen: torch.Generator
    ) -> torch.Tensor:
        first = torch.randint(len(points), (m,), generator=gen)
        p1, axis = points[first], -normals[first]  # (m, 3), closing axis into the object
        p2, ok = self._opposite(points, normals, p1, axis)
        p1, p2 = p1[ok], p2[ok]
        if len(p1) == 0:
            return torch.empty(0, 4, 4, dtype=torch.float64)
        x = torch.nn.functional.normalize(p2 - p1, dim=-1)  # (m', 3)
        grasps = self._frames((p1 + p2) / 2, x, gen)
        return grasps[self._hand_clear(grasps, points)]

    def _opposite(
        self, points: torch.Tensor, normals: torch.Tensor, p1: torch.Tensor, axis: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """The nearest point along each ray whose normal points along it, and which rays had one.

        Distances along and across each ray come from (m, 3) × (3, N) products rather than an
        (m, N, 3) difference, four times less work on the (m, N) pairs.
        """
        center = points.mean(0)  # products about the cloud's centre keep the rounding small
        pts, p1 = points - center, p1 - center
        along = axis @ pts.T - (axis * p1).sum(-1, keepdim=True)  # (m, N) [m]
        dist2 = (pts * pts).sum(-1)[None] - 2 * p1 @ pts.T + (p1 * p1).sum(-1, keepdim=True)
        radial2 = dist2 - along**2
        facing = axis @ normals.T > math.cos(self.cone)
        hit = (along > self.min_width) & (along < self.max_width)
        hit &= (radial2 < self.ray_radius**2) & facing
        along = torch.where(hit, along, torch.full_like(along, math.inf))
        nearest = along.argmin(dim=1)
        return points[nearest], hit.any(dim=1)

    def _frames(self, center: torch.Tensor, x: torch.Tensor, gen: torch.Generator) -> torch.Tensor:
        """Grasp frames (m'·A, 4, 4): closing axis x, approaches spun around it."""
        m, k = len(center), self.approaches
        helper = torch.where(
            (x[:, :1].abs() < 0.9),
            torch.tensor([1.0, 0, 0], dtype=x.dtype),
            torch.tensor([0, 1.0, 0], dtype=x.dtype),
        )
        a = torch.nn.functional.normalize(torch.linalg.cross(x, helper, dim=-1), dim=-1)
        b = torch.linalg.cross(x, a, dim=-1)
        theta = (torch.arange(k, dtype=x.dtype) * 2 * math.pi / k)[None] + (
            torch.rand(m, 1, generator=gen, dtype=x.dtype) * 2 * math.pi / k
        )  # (m, k)
        z = torch.cos(theta)[..., None] * a[:, None] + torch.sin(theta)[..., None] * b[:, None]
        x = x[:, None].expand(m, k, 3)
        y = torch.linalg.cross(z, x, dim=-1)
        low, high = self.depth
        depth = low + (high - low) * torch.rand(m, k, 1, generator=gen, dtype=x.dtype)
        T = torch.zeros(m, k, 4, 4, dtype=x.dtype)
        T[..., :3, 0], T[..., :3, 1], T[..., :3, 2] = x, y, z
        T[..., :3, 3] = center[:, None] - depth * z
        T[..., 3, 3] = 1.0
        return T.reshape(m * k, 4, 4)

    def _hand_clear(self, grasps: torch.Tensor, points: torch.Tensor) -> torch.Tensor:
        """(K,) True where no object point lies inside the palm or an open finger.

        Most candidates collide, so a coarse pass over every `SCREEN_STRIDE`-th point rejects
        them cheaply first; the survivors are checked against all points (the same answer as a
        single full pass).
        """
        centers, halves = gripper.box_arrays(gripper.MAX_OPENING, padding=0.0, wrist=True)
        centers, halves = torch.as_tensor(centers), torch.as_tensor(halves)
        clear = _no_point_inside(grasps, points[::SCREEN_STRIDE], centers, halves)
        survivors = torch.nonzero(clear)[:, 0]
        clear[survivors] = _no_point_inside(grasps[survivors], points, centers, halves)
        return clear


def _no_point_inside(
    grasps: torch.Tensor, points: torch.Tensor, centers: torch.Tensor, halves: torch.Tensor
) -> torch.Tensor:
    """(K,) True where none of `points` (N, 3) lies in a box (centers, half extents in the grasp
    frame) of grasp k."""
    clear = []
    for chunk in grasps.split(1024):  # bounds memory at (1024, N, boxes)
        R, t = chunk[:, :3, :3], chunk[:, :3, 3]
        local = torch.einsum("kji,kpj->kpi", R, points[None] - t[:, None])  # grasp frame
        inside = ((local[:, :, None] - centers).abs() < halves).all(-1)  # (k, N, boxes)
        clear.append(~inside.any(dim=(1, 2)))
    return torch.cat(clear) if clear else torch.zeros(0, dtype=torch.bool)
