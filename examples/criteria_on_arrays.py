"""Run the execution and collision criteria on your own arrays, without any simulator.

The arrays below stand in for a depth sensor: a table-top environment cloud with a box on it,
the robot base pose, and candidate grasps (4×4 world-frame poses, +z approach, +x closing).
`score` takes the criterion objects directly, so it works with or without the compiler;
`main` then evaluates the same grasps through the compiled `reach_and_clear.grace`.

Run: python examples/criteria_on_arrays.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from gracelang.context import Context
from gracelang.criteria.base import Criterion
from gracelang.criteria.registry import REGISTRY

HERE = Path(__file__).parent


def table_scene(seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(environment points (M, 3), T_world_base (4, 4)): a table at z = 0 with a box on it."""
    rng = np.random.default_rng(seed)
    table = np.c_[rng.uniform(0.2, 0.9, 6000), rng.uniform(-0.4, 0.4, 6000), np.zeros(6000)]
    box = np.c_[
        rng.uniform(0.55, 0.65, 1500), rng.uniform(0.10, 0.20, 1500), rng.uniform(0.0, 0.15, 1500)
    ]
    T_world_base = np.eye(4)
    T_world_base[:3, 3] = [0.0, 0.0, 0.0]  # the arm stands at the table's near edge
    return np.concatenate([table, box]), T_world_base


def top_down_grasps(center: np.ndarray, heights: np.ndarray) -> np.ndarray:
    """Grasps (B, 4, 4) pointing down (+z of the grasp = world -z) above `center`."""
    T = np.tile(np.eye(4), (len(heights), 1, 1))
    T[:, :3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:, :3, 3] = center + np.c_[np.zeros((len(heights), 2)), heights]
    return T


def score(criteria: dict[str, Criterion], grasps: np.ndarray, context: Context) -> dict:
    """Probabilities (B,) per criterion, and their gradient w.r.t. the grasp position."""
    T = torch.as_tensor(grasps, dtype=torch.float64).requires_grad_(True)
    out = {}
    for name, criterion in criteria.items():
        logits = criterion.logits(T, context)
        (grad,) = torch.autograd.grad(logits.sum(), T)
        out[name] = (torch.sigmoid(logits).detach().numpy(), grad[:, :3, 3].numpy())
    return out


def main() -> None:
    cloud, T_world_base = table_scene()
    context = Context.from_arrays(environment_points=cloud, T_world_base=T_world_base)
    # grasp origins from 30 cm down to 8 cm above the table next to the box: the lowest ones
    # put the palm into the table; the finger tips sit 10.5 cm below the origin
    grasps = top_down_grasps(np.array([0.5, 0.0, 0.0]), np.linspace(0.30, 0.08, 6))
    criteria = {
        "clear": REGISTRY.create("collision.boxes", clearance=0.0025, sharpness=1000.0),
        "reachable": REGISTRY.create("execution.reach", pregrasp=0.05),
    }
    for name, (p, grad) in score(criteria, grasps, context).items():
        print(f"{name:10s} p = {np.array2string(p, precision=3)}")
        print(f"{'':10s} d logit/d z = {np.array2string(grad[:, 2], precision=1)}")
    try:
        from gracelang import compile_file  # the compiled route, once the compiler is there
    except ImportError:
        print("(gracelang.compile_file not available in this checkout: skipped the .grace route)")
        return
    hierarchy = compile_file(HERE / "reach_and_clear.grace")
    evaluation = hierarchy.evaluate(torch.as_tensor(grasps), context)
    best = int(torch.argmax(evaluation.utility))
    print(f"utility U = {np.array2string(evaluation.utility.detach().numpy(), precision=3)}")
    print(evaluation.explain(best))


if __name__ == "__main__":
    main()
