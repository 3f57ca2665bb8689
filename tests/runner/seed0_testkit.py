"""The main job's seed-0 run on the shelf with rules/handover.grace, and its pinned reference.

The run's ten best grasps come out of ten rounds of selection among fifty lineages, and that
amplifies the last bits of the floating-point results: a relative change of 1e-10 in the
perceived cloud moves them by up to 3 cm (the best U by up to 0.02), while fixed grasps keep
their utilities to ~1e-6. Machines whose CPUs take other kernels in the numeric libraries (BLAS,
vector maths) perceive the same scene with other last bits, so the pinned run holds only where
the perception is bit for bit the pin's (`perception_digest`); the pinned grasps' utilities hold
everywhere.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.context import Context
from gracelang.runner import RunRequest

ROOT = Path(__file__).parents[2]
RULES = ROOT / "rules" / "handover.grace"
SCENE = "shelf"
SEED = 0
REFERENCE = Path(__file__).parent / "fixtures" / "handover_shelf_seed0.json"


def request(out: Path, workers: int) -> RunRequest:
    """The job the reference pins (no pictures: they do not change the grasps)."""
    return RunRequest(
        rules=RULES, scene=SCENE, overrides={"seed": SEED}, out=out, render=False, workers=workers
    )


def perceived() -> Context:
    """The context the job optimizes on: the scene built and perceived with the job's seed."""
    from gracelang import sim
    from gracelang.runner.display import Display
    from gracelang.runner.stages import perceive_scene

    scene = sim.load_scene(SCENE)
    with sim.build_world(scene, seed=SEED) as world:
        return perceive_scene(Display(quiet=True), world, scene.target, SEED).context


def perception_digest(context: Context) -> str:
    """sha256 of the perceived arrays' bytes: the target's points, normals and part labels and
    the environment's points."""
    cloud = context.object
    digest = hashlib.sha256()
    for array in (cloud.points, cloud.normals, cloud.part_labels, context.environment_points):
        if array is not None:
            digest.update(np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def load_reference() -> dict[str, Any]:
    return json.loads(REFERENCE.read_text())
