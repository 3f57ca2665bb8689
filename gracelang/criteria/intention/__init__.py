"""Intention criteria: does the grasp suit what the user wants to do with the object?

`RegionIntention` (`intention.region`) scores grasps against the task table; `grasped_part`
measures which part a grasp holds. Reading the task from a sentence is its own stage,
`gracelang.intent`. Exports load on first use, so that the task table (data) is read without
torch.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    "grasped_part": "gracelang.criteria.intention.contact",
    "grasped_part_counts": "gracelang.criteria.intention.contact",
    "RegionDistances": "gracelang.criteria.intention.region",
    "RegionIntention": "gracelang.criteria.intention.region",
    "TaskRow": "gracelang.criteria.intention.table",
    "TaskTable": "gracelang.criteria.intention.table",
    "task_table": "gracelang.criteria.intention.table",
}
__all__ = [
    "RegionDistances",
    "RegionIntention",
    "TaskRow",
    "TaskTable",
    "grasped_part",
    "grasped_part_counts",
    "task_table",
]

if TYPE_CHECKING:
    from gracelang.criteria.intention.contact import grasped_part, grasped_part_counts
    from gracelang.criteria.intention.region import RegionDistances, RegionIntention
    from gracelang.criteria.intention.table import TaskRow, TaskTable, task_table

__getattr__ = lazy_exports(__name__, _SOURCES, globals())
