"""Embed the compiler: register a criterion, compile a `.grace` file, evaluate a batch.

Run: python examples/embed_compiler.py
"""

from __future__ import annotations

from pathlib import Path

import torch

import gracelang
from gracelang.schema.params import Param


@gracelang.register("example.height")
class Height(gracelang.Criterion):
    """The grasp origin is above a minimum height."""

    params = (
        Param("minimum", "length", 0.1, "lowest acceptable height"),
        Param("sharpness", "number", 100.0, "slope of the logit", 0.0, None, low_open=True),
    )

    def logits(self, T_world_grasp: torch.Tensor, context: gracelang.Context) -> torch.Tensor:
        z = T_world_grasp[:, 2, 3]  # (B,) [m]
        return self.settings["sharpness"] * (z - self.settings["minimum"])


@gracelang.register("example.top_down")
class TopDown(gracelang.Criterion):
    """The approach axis (+z of the grasp) points down."""

    params = (Param("sharpness", "number", 10.0, "slope of the logit", 0.0, None, low_open=True),)

    def logits(self, T_world_grasp: torch.Tensor, context: gracelang.Context) -> torch.Tensor:
        return -self.settings["sharpness"] * T_world_grasp[:, 2, 2]


def main() -> None:
    hierarchy = gracelang.compile_file(Path(__file__).with_name("height_first.grace"))
    T_world_grasp = torch.eye(4, dtype=torch.float64).repeat(3, 1, 1)  # (3, 4, 4)
    T_world_grasp[:, 2, 3] = torch.tensor([0.3, 0.3, 0.1])
    T_world_grasp[:2, :3, :3] = torch.diag(torch.tensor([1.0, -1.0, -1.0]))  # first two: down
    T_world_grasp[1, 2, 3] = 0.05
    evaluation = hierarchy.evaluate(T_world_grasp, gracelang.Context())
    print(hierarchy)
    print("U:", [round(u, 4) for u in evaluation.utility.tolist()])
    for index in range(3):
        print(evaluation.explain(index))


if __name__ == "__main__":
    main()
