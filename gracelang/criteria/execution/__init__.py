"""Execution criteria: can the arm reach the grasp and its pre-grasp, well conditioned?"""

from gracelang.criteria.execution.reach import ReachCriterion

__all__ = ["ReachCriterion"]
