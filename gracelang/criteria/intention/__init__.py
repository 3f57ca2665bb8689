"""Intention criteria: does the grasp suit what the user wants to do with the object?"""

from gracelang.criteria.intention.region import RegionDistances, RegionIntention
from gracelang.criteria.intention.table import TaskRow, TaskTable, task_table

__all__ = ["RegionDistances", "RegionIntention", "TaskRow", "TaskTable", "task_table"]
