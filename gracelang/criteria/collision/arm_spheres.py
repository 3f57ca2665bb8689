"""The Panda arm as spheres: fitted to its collision meshes, placed by the torch kinematics.

The spheres (`arm_spheres.json`, made by `fit_arm_spheres`) enclose the example-robot-data
collision meshes of `panda_link1` .. `panda_link7`. The base (`panda_link0`) never moves and
stands on its support, so it is left out, as the simulator's collision queries leave it out; the
hand is `collision.boxes`' job (its boxes model the palm, fingers and wrist flange exactly).
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import torch

SPHERES_FILE = Path(__file__).with_name("arm_spheres.json")
ARM_LINKS = tuple(f"panda_link{k}" for k in range(1, 8))  # link k moves with joint k


@dataclass(frozen=True)
class ArmSpheres:
    """Sphere centres in their link's frame and radii, flattened over the links."""

    link: torch.Tensor  # (S,) int64: index of the joint whose frame carries the sphere
    centres: torch.Tensor  # (S, 3) float64 [m], in that joint's frame
    radii: torch.Tensor  # (S,) float64 [m]
    link_centres: torch.Tensor  # (n, 3) [m] per link: a ball around all of its spheres ...
    link_radii: torch.Tensor  # (n,) [m] ... for culling links far from every obstacle

    def __len__(self) -> int:
        return len(self.radii)


@functools.lru_cache(maxsize=1)
def load() -> ArmSpheres:
    """The shipped spheres, read once per process."""
    data = json.loads(SPHERES_FILE.read_text())
    links, rows = [], []
    for k, name in enumerate(ARM_LINKS):
        for row in data["links"][name]:
            links.append(k)
            rows.append(row)
    table = torch.tensor(rows, dtype=torch.float64)
    link = torch.tensor(links)
    centres, radii = table[:, :3].contiguous(), table[:, 3].contiguous()
    ball_centres, ball_radii = [], []
    for k in range(len(ARM_LINKS)):  # centred on the mean of the link's sphere centres
        c, r = centres[link == k], radii[link == k]
        middle = c.mean(0)
        ball_centres.append(middle)
        ball_radii.append(((c - middle).norm(dim=1) + r).max())
    return ArmSpheres(link, centres, radii, torch.stack(ball_centres), torch.stack(ball_radii))
