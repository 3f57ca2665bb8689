"""Execution criteria: can the arm reach the grasp and its pre-grasp, well conditioned?"""

from gracelang.criteria.execution.reach import ReachCriterion
from gracelang.criteria.execution.robot import find_panda_urdf, load_panda

__all__ = ["ReachCriterion", "find_panda_urdf", "load_panda"]
