"""The tasks, object kinds and part names that `when` conditions may test, read as data.

They come from the task table that `intention.region` scores against
(`gracelang/criteria/intention/tasks.toml`): its tasks, the object kinds it has rows for and
the part names its rows mention. Only the TOML text is read; no criterion code is imported.
"""

from __future__ import annotations

import tomllib
from functools import cache
from importlib import resources

from gracelang.lang.conditions import Vocabulary

_TABLE = ("gracelang.criteria.intention", "tasks.toml")
_NOT_A_KIND = "default"  # the row of kinds the table does not name
_NOT_A_PART = "*"  # every part not named in the other list


@cache
def default_vocabulary() -> Vocabulary:
    """The vocabulary of the built-in task table, read once."""
    package, name = _TABLE
    data = tomllib.loads(resources.files(package).joinpath(name).read_text(encoding="utf-8"))
    return vocabulary_of(data)


def vocabulary_of(table: dict) -> Vocabulary:
    """The vocabulary of a decoded task table (`[TASK.KIND]` rows of `prefer` and `avoid`)."""
    tasks: list[str] = []
    kinds: dict[str, None] = {}
    parts: dict[str, None] = {}
    for task, rows in table.items():
        tasks.append(task)
        for kind, row in rows.items() if isinstance(rows, dict) else ():
            if kind != _NOT_A_KIND:
                kinds[kind] = None
            for key in ("prefer", "avoid"):
                for part in row.get(key, []) if isinstance(row, dict) else []:
                    if part != _NOT_A_PART:
                        parts[part] = None
    return Vocabulary(tuple(sorted(tasks)), tuple(sorted(kinds)), tuple(sorted(parts)))
