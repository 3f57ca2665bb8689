"""An arm as spheres: fitted to its collision meshes, placed by the torch kinematics.

The Panda's spheres (`arm_spheres.json`, made by `fit_arm_spheres`) ship: they enclose the
example-robot-data collision meshes of `panda_link1` .. `panda_link7`. Another robot's are
fitted the same way to the meshes of its chain's links on first use and cached by the arm's
content hash (`robot_spheres.for_robot`). The base (`panda_link0`) never moves and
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


GROUPS_PER_LINK = 2  # culling balls per link, each around the spheres of one half of it


@dataclass(frozen=True)
class ArmSpheres:
    """Sphere centres in their link's frame and radii, flattened over the links, and the
    culling groups: a ball around each half of a link's spheres."""

    link: torch.Tensor  # (S,) int64: index of the joint whose frame carries the sphere
    centres: torch.Tensor  # (S, 3) float64 [m], in that joint's frame
    radii: torch.Tensor  # (S,) float64 [m]
    group: torch.Tensor  # (S,) int64: the culling group of each sphere
    group_link: torch.Tensor  # (G,) int64: the link of each group
    group_centres: torch.Tensor  # (G, 3) [m] in the link's frame
    group_radii: torch.Tensor  # (G,) [m]: the ball holds every sphere of the group

    def __len__(self) -> int:
        return len(self.radii)


@functools.lru_cache(maxsize=1)
def load() -> ArmSpheres:
    """The shipped Panda's spheres, read once per process, grouped for culling."""
    data = json.loads(SPHERES_FILE.read_text())
    return grouped([data["links"][name] for name in ARM_LINKS])


def grouped(links: list[list[list[float]]]) -> ArmSpheres:
    """Spheres [[x, y, z, r], ...] per link k (the link joint k moves), grouped for culling."""
    link_ids, rows = [], []
    for k, spheres in enumerate(links):
        for row in spheres:
            link_ids.append(k)
            rows.append(row)
    table = torch.tensor(rows, dtype=torch.float64)
    link = torch.tensor(link_ids)
    centres, radii = table[:, :3].contiguous(), table[:, 3].contiguous()
    group = torch.empty_like(link)
    group_link: list[int] = []
    group_centres: list[torch.Tensor] = []
    group_radii: list[torch.Tensor] = []
    for k in range(len(links)):  # halves along the link's longest extent
        mine = torch.nonzero(link == k)[:, 0]
        if not len(mine):  # a link without collision geometry
            continue
        c = centres[mine]
        axis = torch.linalg.svd(c - c.mean(0), full_matrices=False).Vh[0]
        order = mine[torch.argsort((c - c.mean(0)) @ axis)]
        for part in torch.tensor_split(order, GROUPS_PER_LINK):
            middle = centres[part].mean(0)
            group[part] = len(group_link)
            group_link.append(k)
            group_centres.append(middle)
            group_radii.append(((centres[part] - middle).norm(dim=1) + radii[part]).max())
    return ArmSpheres(
        link,
        centres,
        radii,
        group,
        torch.tensor(group_link),
        torch.stack(group_centres),
        torch.stack(group_radii),
    )
