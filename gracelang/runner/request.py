"""What a user asks `gracec RULES --scene ...` to do, as one typed object."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gracelang.robots import DEFAULT_ROBOT


@dataclass(frozen=True)
class RunRequest:
    rules: Path
    scene: str  # built-in name or path of a scene file
    target: str | None = None  # object name in the scene; default: the sentence's, or the scene's
    say: str | None = None  # e.g. "hand over the scissors"
    method: str | None = None  # default: the file's optimize block, else grace
    overrides: dict[str, Any] = field(default_factory=dict)  # samples, steps, seed, ...
    top: int | None = None  # grasps to execute; default: the method's `top`
    execute: bool = True
    out: Path | None = None  # default: a new folder under runs/
    render: bool = True
    export: str | None = None  # also write the grasps in this gracelang.io format
    workers: int = 1  # processes that execute the grasps (1: in this one; same outcomes)
    extraction: str = "extract"  # how executed grasps take the object away (sim.extraction)
    motion: str = "kinematic"  # how the arm goes to the grasp: kinematic or tracked (sim.execute)
    min_level: int = 1  # execute only grasps whose levels 1..min_level hold; none: refuse
    robot: str = DEFAULT_ROBOT  # the robot the criteria model: a shipped name or a description file

    @property
    def seed(self) -> int:
        return int(self.overrides.get("seed") or 0)
