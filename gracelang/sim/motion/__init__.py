"""Motions a controller can run: joint paths planned with OMPL, checked against the scene and the
arm itself, timed within the joint limits (TOPP-RA), as `Trajectory` records
(docs/trajectories.md)."""

from gracelang.sim.motion.trajectory import Segment, Trajectory

__all__ = ["Segment", "Trajectory"]
