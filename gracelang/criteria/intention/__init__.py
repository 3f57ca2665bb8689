"""Intention criteria: does the grasp suit what the user wants to do with the object?

`RegionIntention` (`intention.region`) scores grasps against the task table; `read_intent`
reads the task from what the user says; `grasped_part` measures which part a grasp holds.
"""

from gracelang.criteria.intention.contact import grasped_part, grasped_part_counts
from gracelang.criteria.intention.region import RegionDistances, RegionIntention
from gracelang.criteria.intention.sentence import Intent, read_intent
from gracelang.criteria.intention.table import TaskRow, TaskTable, task_table

__all__ = [
    "Intent",
    "RegionDistances",
    "RegionIntention",
    "TaskRow",
    "TaskTable",
    "grasped_part",
    "grasped_part_counts",
    "read_intent",
    "task_table",
]
