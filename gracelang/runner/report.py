"""The outcome of a run: what was asked, what was found, what happened; as JSON and a table."""

from __future__ import annotations

import json
import platform
from dataclasses import asdict, dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

PACKAGES = (
    "gracelang",
    "torch",
    "numpy",
    "pin",
    "coal",
    "python-fcl",
    "casadi",
    "pybullet",
    "lark",
    "trimesh",
)


def versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


@dataclass(frozen=True)
class ExecutedGrasp:
    rank: int  # 1 = highest utility
    utility: float
    success: bool
    category: str
    detail: str
    seconds: float


@dataclass
class RunReport:
    rules: str
    spec_hash: str
    scene: str
    target: str
    seed: int
    method: str
    params: dict[str, Any]
    task: str | None = None
    intent: dict[str, Any] | None = None
    criteria: list[str] = field(default_factory=list)
    grasps_found: int = 0
    best_utility: float | None = None
    executed: list[ExecutedGrasp] = field(default_factory=list)
    no_grasp_reason: str | None = None
    timings: dict[str, float] = field(default_factory=dict)
    versions: dict[str, str] = field(default_factory=versions)
    files: dict[str, str] = field(default_factory=dict)
    sensor: dict[str, Any] | None = None  # a sensor run: the input, frames, plane, target

    @property
    def successes(self) -> int:
        return sum(g.success for g in self.executed)

    def to_json(self) -> str:
        data = asdict(self)
        data["summary"] = {
            "outcome": "no_grasp"
            if self.no_grasp_reason
            else "executed"
            if self.executed
            else "not_executed",
            "successes": self.successes,
            "executed": len(self.executed),
            "top1_success": bool(self.executed and self.executed[0].success),
        }
        return json.dumps(data, indent=2, default=float)

    def write(self, folder: Path) -> Path:
        path = folder / "report.json"
        self.files["report"] = str(path)
        path.write_text(self.to_json() + "\n", encoding="utf-8")
        return path
