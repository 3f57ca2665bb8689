"""bench_engines' cause of a disagreement between the two engines, on synthetic outcomes."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[2] / "benchmarks"))
from bench_engines import Judged, cause

from gracelang.sim.grip import Grip
from gracelang.sim.outcome import GRASP_FAILURE, SUCCESS, TrialOutcome

FIRM = Grip(None, 0.01, 0.001)
TURNED = Grip(None, float(np.radians(30)), 0.001)
HELD = TrialOutcome(True, SUCCESS, "held through the shake", grip=FIRM)
LOOSE = TrialOutcome(True, SUCCESS, "held through the shake", grip=TURNED)
DROPPED = TrialOutcome(False, GRASP_FAILURE, "dropped during the shake", grip=TURNED)
HIT = TrialOutcome.failed(GRASP_FAILURE, "collision on the approach", {})


def judged(pybullet: TrialOutcome, mujoco: TrialOutcome) -> Judged:
    return Judged("box", 0, (pybullet, mujoco), (None, None))


def test_agreeing_engines_have_no_cause():
    assert cause(judged(HELD, HELD)) is None
    assert cause(judged(HIT, DROPPED)) is None  # both not held, neither firm


def test_each_disagreement_names_the_engine_and_the_measurement():
    assert cause(judged(HIT, HELD)) == "approach: a collision in pybullet only"
    assert cause(judged(DROPPED, HELD)) == "held: in mujoco only"
    assert cause(judged(HELD, LOOSE)) == "firm: in pybullet only; turned in mujoco"
