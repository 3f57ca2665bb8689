"""`report.json`: what a run was asked, what it found and what happened, built by keyword."""

from __future__ import annotations

import json
import math
import platform
from dataclasses import asdict, dataclass, field
from importlib import metadata
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from gracelang.artifacts.folder import RunFolder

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
    """One executed grasp. `firm`: a success whose grip was firm (gracelang.sim.grip: rose
    ≥ 90 % of the lift, turned < 15° and slid < 1 cm in the hand from the end of closing to the
    end of the hold); `rise`, `rotation` and `slip` are those measurements, None where the hand
    never closed (and `rise` also where the extraction lifted nothing)."""

    rank: int  # 1 = highest utility
    utility: float
    success: bool
    category: str
    detail: str
    seconds: float
    firm: bool = False
    rise: float | None = None  # object height gain / the hand's commanded one
    rotation: float | None = None  # [rad] turned in the hand
    slip: float | None = None  # [m] slid in the hand, at the TCP

    def grip_text(self) -> str:
        """E.g. "rose 99 % of the lift, turned 3°, slid 0.2 cm in the hand" ("" unmeasured)."""
        if self.rotation is None or self.slip is None:
            return ""
        rise = "" if self.rise is None else f"rose {self.rise:.0%} of the lift, "
        turned = f"turned {math.degrees(self.rotation):.0f}°"
        return f"{rise}{turned}, slid {self.slip * 100:.1f} cm in the hand"

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ExecutedGrasp:
        """From report.json's `executed` entry (one written without the grip reads as not firm)."""
        return cls(**data)


@dataclass(kw_only=True)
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
    iterations: int | None = None  # outer iterations the optimizer ran
    deadline_cut: bool = False  # the `deadline` parameter stopped the optimizer early
    executed: list[ExecutedGrasp] = field(default_factory=list)
    execution: dict[str, str] | None = None  # how they were executed: motion, extraction
    no_grasp_reason: str | None = None
    infeasible: str | None = None  # which level no grasp reaches and what blocks it
    refusal: str | None = None  # why grasps were found but not executed (`--min-level`)
    timings: dict[str, float] = field(default_factory=dict)
    versions: dict[str, str] = field(default_factory=versions)
    files: dict[str, str] = field(default_factory=dict)
    sensor: dict[str, Any] | None = None  # a sensor run: the input, frames, plane, target

    @property
    def successes(self) -> int:
        return sum(g.success for g in self.executed)

    @property
    def firm_successes(self) -> int:
        return sum(g.firm for g in self.executed)

    @property
    def outcome(self) -> str:
        """no_grasp, refused, executed or not_executed."""
        if self.no_grasp_reason:
            return "no_grasp"
        if self.refusal:
            return "refused"
        return "executed" if self.executed else "not_executed"

    def to_json(self) -> str:
        data = asdict(self)
        data["summary"] = {
            "outcome": self.outcome,
            "successes": self.successes,
            "firm_successes": self.firm_successes,
            "executed": len(self.executed),
            "top1_success": bool(self.executed and self.executed[0].success),
        }
        return json.dumps(data, indent=2, default=float)

    def write(self, folder: RunFolder, name: str = "report.json") -> None:
        """NAME in the staged run folder, listed in `files` as it will be once published."""
        path = folder.path(name)
        self.files["report"] = folder.published(path)
        path.write_text(self.to_json() + "\n", encoding="utf-8")
