"""Intention criteria: does the grasp suit what the user wants to do with the object?

`RegionIntention` (`intention.region`) scores grasps against the task table; `read_intent`
reads the task from what the user says.
"""

from gracelang.criteria.intention.region import RegionDistances, RegionIntention
from gracelang.criteria.intention.sentence import Intent, read_intent
from gracelang.criteria.intention.table import TaskRow, TaskTable, task_table

__all__ = [
    "Intent",
    "RegionDistances",
    "RegionIntention",
    "TaskRow",
    "TaskTable",
    "read_intent",
    "task_table",
]
