"""Write `fixtures/region_reference.npz`: intention.region's values and gradients on fixed
inputs, as the implementation of the day computes them.

Made once with the all-pairs implementation (commit 44c9f65, before the culled one) so that
`test_region_reference.py` can check every later implementation against it. Rerun only to
add cases, and then from that commit:

    PYTHONPATH=$PWD python tests/criteria/intention/make_region_fixture.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).parent))
from intent_testkit import stick_context, top_down_grasps

from gracelang.context import Context
from gracelang.criteria.intention import RegionIntention
from gracelang.geometry import se3
from gracelang.sampling import AntipodalSampler

OUT = Path(__file__).parent / "fixtures" / "region_reference.npz"
# (case name, criterion settings): the shipped rules' settings and a wider temperature
SETTINGS = {
    "handover": {"task": "handover", "radius": 0.03},
    "use": {"task": "use", "radius": 0.03},
    "hold": {"task": "hold", "radius": 0.001, "sharpness": 1000.0},
    "use_tau5mm": {"task": "use", "radius": 0.03, "smoothing": 0.005},
}


def perceived(scene: str, every: int = 2) -> Context:
    """The target's labelled cloud from the built-in scene (every other point: smaller file)."""
    from gracelang import sim

    with sim.build_world(scene) as world:
        target = world.scene.target
        cloud = sim.perceive(world, target=target).context(target).object
    return Context.from_arrays(
        cloud.points[::every],
        part_labels=cloud.part_labels[::every],
        part_names=cloud.part_names,
        object_kind=cloud.kind,
    )


def grasps(context: Context, seed: int) -> torch.Tensor:
    """Sampler grasps, their jittered children, and grasps 2-30 cm away (the gate, the cull).

    The sampler centres a grasp on a cloud point, where |u_y| = 0 is a kink of the distance
    (its gradient there is any subgradient, and rounding picks one): a 1 mm, 0.01 rad jitter
    moves every grasp off it.
    """
    T = AntipodalSampler().sample(context.object, 24, seed=seed)
    gen = torch.Generator().manual_seed(seed)
    kink = torch.tensor([0.001] * 3 + [0.01] * 3, dtype=torch.float64)
    T = se3.perturb(T, torch.randn(24, 6, generator=gen, dtype=torch.float64) * kink)
    near = torch.tensor([0.01] * 3 + [0.1] * 3, dtype=torch.float64)
    far = torch.tensor([0.1] * 3 + [1.0] * 3, dtype=torch.float64)
    jitter = torch.randn(24, 6, generator=gen, dtype=torch.float64)
    return torch.cat([T, se3.perturb(T, jitter * near), se3.perturb(T[:12], jitter[:12] * far)])


def stick_grasps() -> torch.Tensor:
    ys = np.linspace(-0.09, 0.09, 13)
    return torch.cat(
        [
            top_down_grasps(ys),
            top_down_grasps(ys, height=0.03, yaw=0.4),
            top_down_grasps(ys[::3], height=-0.01, yaw=1.2),
        ]
    )


def evaluate(criterion: RegionIntention, T: torch.Tensor, context: Context) -> dict:
    T = T.clone().requires_grad_(True)
    logits = criterion.logits(T, context)
    (grad,) = torch.autograd.grad(logits.sum(), T)
    d = criterion.distances(T.detach(), context)
    return {
        "logits": logits.detach().numpy(),
        "grad": grad.numpy(),
        "distances": np.stack([d.preferred.numpy(), d.avoided.numpy(), d.object.numpy()], 1),
    }


def main() -> None:
    contexts = {
        "knife": (stick_context("knife"), stick_grasps()),
        "scissors": (stick_context("scissors", seed=3), stick_grasps()),
        "shelf": (ctx := perceived("shelf"), grasps(ctx, 0)),
        "diner": (ctx := perceived("diner"), grasps(ctx, 1)),
    }
    out: dict[str, np.ndarray] = {}
    for cname, (context, T) in contexts.items():
        cloud = context.object
        out[f"{cname}/points"] = cloud.points
        out[f"{cname}/labels"] = cloud.part_labels
        out[f"{cname}/names"] = np.array(cloud.part_names)
        out[f"{cname}/kind"] = np.array(cloud.kind)
        out[f"{cname}/T"] = T.numpy()
        for sname, settings in SETTINGS.items():
            for key, value in evaluate(RegionIntention(**settings), T, context).items():
                out[f"{cname}/{sname}/{key}"] = value
    np.savez_compressed(OUT, **out)
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB, {len(out)} arrays)")


if __name__ == "__main__":
    main()
