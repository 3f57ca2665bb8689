"""The result of one simulated grasp trial, with the paper's Table IV failure categories."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gracelang.sim.motion.trajectory import Trajectory

SUCCESS = "success"
ROBOT_ERROR = "robot_error"  # no IK solution or no collision-free plan to the pre-grasp
GRASP_FAILURE = "grasp_failure"  # collision on the way in, or the object was dropped
NO_GRASP = "no_grasp"  # no grasp above the utility threshold (decided by the caller)
SIM_ERROR = "sim_error"  # PyBullet itself failed during the trial (not a paper category)
DISTURBED = "disturbed"  # tracked motion: a neighbour knocked or the target pushed before closing
CATEGORIES = (SUCCESS, ROBOT_ERROR, GRASP_FAILURE, NO_GRASP, SIM_ERROR, DISTURBED)
PLANNED = "planned"  # plan_grasp: the motion was made and nothing run (not a trial's category)


@dataclass(frozen=True)
class TrialOutcome:
    """What happened to one grasp: `category` is one of CATEGORIES; `detail` says why."""

    success: bool
    category: str
    detail: str
    timings: dict[str, float] = field(default_factory=dict)  # [s] wall time per phase
    moved: float = 0.0  # [m] how far the object went during the extraction (0: not closed)
    motion: str = ""  # the extraction that ran, e.g. "lift 3.0 cm + retreat 12.0 cm"
    trajectory: Trajectory | None = None  # the timed arm motion, where the hand closed

    @classmethod
    def failed(cls, category: str, detail: str, timings: dict[str, float]) -> TrialOutcome:
        return cls(False, category, detail, dict(timings))
