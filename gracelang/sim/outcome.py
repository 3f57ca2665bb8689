"""The result of one simulated grasp trial, with the paper's Table IV failure categories."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from gracelang.sim.grip import Grip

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
    """What happened to one grasp: `category` is one of CATEGORIES; `detail` says why.

    `grip` is how the object sat in the hand from the end of closing to the end of the hold
    (gracelang.sim.grip), for every trial that closed the hand; `firm` is success with a firm
    grip.
    """

    success: bool
    category: str
    detail: str
    timings: dict[str, float] = field(default_factory=dict)  # [s] wall time per phase
    moved: float = 0.0  # [m] how far the object went during the extraction (0: not closed)
    motion: str = ""  # the extraction that ran, e.g. "lift 3.0 cm + retreat 12.0 cm"
    trajectory: Trajectory | None = None  # the timed arm motion, where the hand closed
    grip: Grip | None = None  # rise, rotation and slip in the hand, where the hand closed

    @property
    def firm(self) -> bool:
        """A success whose grip is firm: rose, turned and slid within gracelang.sim.grip's."""
        return self.success and self.grip is not None and self.grip.firm

    @classmethod
    def failed(cls, category: str, detail: str, timings: dict[str, float]) -> TrialOutcome:
        return cls(False, category, detail, dict(timings))
