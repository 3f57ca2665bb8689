"""What the benchmarks of executed runs share: the main job on one scene, quiet, no pictures."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from gracelang.runner import RunRequest, run_job
from gracelang.runner.display import Display

SCENES = ("shelf", "diner", "box", "bowl")  # the built-in scenes these benchmarks run by default


def add_run_arguments(parser: argparse.ArgumentParser, rules: str) -> None:
    """--rules (default `rules`), --scenes, --top and --seed: what `run_on_scene` takes."""
    parser.add_argument("--rules", type=Path, default=Path(rules))
    parser.add_argument("--scenes", nargs="+", default=list(SCENES))
    parser.add_argument("--top", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)


def run_on_scene(rules: Path, scene: str, top: int, seed: int, out: Path, **fields: Any) -> Any:
    """`gracec RULES --scene SCENE --seed SEED --top TOP` as a job (its `RunOutcome`), its run
    folder under `out`; `fields` set more of `RunRequest` (workers, motion, ...)."""
    request = RunRequest(
        rules, scene, overrides={"seed": seed}, top=top, out=out / scene.replace(":", "_"),
        render=False, **fields,
    )  # fmt: skip
    return run_job(request, Display(quiet=True))
