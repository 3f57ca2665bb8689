"""Collision-free joint-space paths with OMPL: a checked straight line, else an OMPL planner
(RRT-Connect by default), shortened by OMPL's path simplifier.

`is_free(q)` is the only link to the simulator. OMPL draws its random numbers from generators
seeded when they are made, from one process-wide seed: every plan sets that seed and makes its
space, planner and simplifier afresh, so the same seed gives the same path in any process and
after any other plan. The planner stops after CHECKS state checks (not after a wall-clock time),
so whether it finds a path does not depend on the machine's load either.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

FreeFn = Callable[[np.ndarray], bool]
STEP = 0.025  # [rad] largest joint-space distance (L2) between two checked states on a motion
CHECKS = 4000  # state checks a plan may spend before it gives up
TIME_GUARD = 20.0  # [s] a plan stops after this long whatever it spent (a safety net only)
# OMPL's single-threaded geometric planners (PRM grows its roadmap in a second thread, which
# cannot call back into Python while the first holds the interpreter)
PLANNERS = (
    "RRTConnect",
    "RRT",
    "RRTstar",
    "InformedRRTstar",
    "BITstar",
    "AORRTC",
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
)


def segment_free(a: np.ndarray, b: np.ndarray, is_free: FreeFn, step: float = STEP) -> bool:
    """True if every state on the straight segment a→b, every `step` rad (L2), is free."""
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
    return all(is_free(a + (b - a) * (k / n)) for k in range(1, n + 1))


def plan(
    q_start: np.ndarray,
    q_goal: np.ndarray,
    is_free: FreeFn,
    lower: np.ndarray,
    upper: np.ndarray,
    seed: int,
    planner: str = "RRTConnect",
    checks: int = CHECKS,
) -> list[np.ndarray] | None:
    """Waypoints from start to goal with free straight segments between them, or None.

    `planner` names an OMPL geometric planner (PLANNERS); `seed` (any int) fixes its random
    draws. None at once when the start or the goal is not free; the straight line is tried
    first (no planner is made when it is free)."""
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {', '.join(PLANNERS)}, not '{planner}'")
    q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    if not (is_free(q_start) and is_free(q_goal)):
        return None
    if segment_free(q_start, q_goal, is_free):
        return [q_start, q_goal]
    return _ompl_plan(q_start, q_goal, is_free, lower, upper, seed, planner, checks)


def _ompl_plan(q_start, q_goal, is_free, lower, upper, seed, planner, checks):
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    dof = len(q_start)
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)  # OMPL's progress lines, and its note that seeding is late
    try:
        ou.RNG.setSeed(_positive(seed))  # every generator made from here on is seeded by it
        space = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        for i in range(dof):
            bounds.setLow(i, float(lower[i]))
            bounds.setHigh(i, float(upper[i]))
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        spent = [0]

        def valid(state) -> bool:
            spent[0] += 1
            return bool(is_free(np.fromiter((state[i] for i in range(dof)), float, dof)))

        si.setStateValidityChecker(valid)
        si.setStateValidityCheckingResolution(STEP / space.getMaximumExtent())
        si.setup()
        start, goal = space.allocState(), space.allocState()
        for i in range(dof):
            start[i], goal[i] = float(q_start[i]), float(q_goal[i])
        problem = ob.ProblemDefinition(si)
        problem.setStartAndGoalStates(start, goal)
        solver = getattr(og, planner)(si)
        solver.setProblemDefinition(problem)
        solver.setup()
        deadline = time.monotonic() + TIME_GUARD
        solver.solve(
            ob.PlannerTerminationCondition(
                lambda: spent[0] >= checks or time.monotonic() > deadline
            )
        )
        if not problem.hasExactSolution():
            return None
        path = problem.getSolutionPath()
        simplifier = og.PathSimplifier(si)
        simplifier.reduceVertices(path)  # drops waypoints a free straight line can skip
        simplifier.ropeShortcutPath(path)  # pulls the path taut between the remaining ones
        out = [
            np.array([path.getState(k)[i] for i in range(dof)]) for k in range(path.getStateCount())
        ]
        out[0], out[-1] = q_start, q_goal
        return out
    finally:
        ou.setLogLevel(level)


def _positive(seed: int) -> int:
    """OMPL's seeds are positive 32-bit integers (0 means: draw one)."""
    return int(seed) % (2**31 - 1) + 1
