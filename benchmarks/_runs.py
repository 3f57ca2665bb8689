"""What the benchmarks of executed runs share: the main job on one scene, quiet, no pictures."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from gracelang.runner import RunRequest, run_job
from gracelang.runner.display import Display


def run_on_scene(rules: Path, scene: str, top: int, seed: int, out: Path, **fields: Any) -> Any:
    """`gracec RULES --scene SCENE --seed SEED --top TOP` as a job (its `RunOutcome`), its run
    folder under `out`; `fields` set more of `RunRequest` (workers, motion, ...)."""
    request = RunRequest(
        rules, scene, overrides={"seed": seed}, top=top, out=out / scene.replace(":", "_"),
        render=False, **fields,
    )  # fmt: skip
    return run_job(request, Display(quiet=True))
