"""The task-to-parts table: which parts of which object kind suit which task.

The rows are data (`tasks.toml`, shipped in the package); users extend or override them with their
own TOML file of the same shape, merged row by row over the built-in one.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from gracelang.errors import BackendError

BACKEND = "intention.region"
DEFAULT_KIND = "default"
WILDCARD = "*"
PART_NAMES = ("handle", "blade", "head", "body", "shaft", "neck", "rim")


@dataclass(frozen=True)
class TaskRow:
    """The parts a grasp for one (task, kind) should lie on (`prefer`) and keep off (`avoid`)."""

    prefer: tuple[str, ...]
    avoid: tuple[str, ...]

    def masks(self, part_names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
        """Boolean masks over `part_names`: (preferred, avoided), resolving the wildcard.

        `*` in one list means every part of this object that the other list does not name.
        """
        names = np.array(part_names, dtype=object)
        prefer = np.isin(names, self.prefer)
        avoid = np.isin(names, self.avoid)
        if WILDCARD in self.prefer:
            prefer = ~avoid
        if WILDCARD in self.avoid:
            avoid = ~prefer
        return prefer.astype(bool), avoid.astype(bool)


@dataclass(frozen=True)
class TaskTable:
    """Rows keyed by task, then by object kind (`default` for kinds without a row)."""

    rows: Mapping[str, Mapping[str, TaskRow]]

    @property
    def tasks(self) -> tuple[str, ...]:
        return tuple(sorted(self.rows))

    def row(self, task: str, kind: str | None) -> TaskRow:
        """The row for `task` on an object of `kind`, falling back to the task's default row."""
        by_kind = self.rows.get(task)
        if by_kind is None:
            raise BackendError(
                BACKEND, f"unknown task {task!r}; the task table defines: {', '.join(self.tasks)}"
            )
        if kind is not None and kind in by_kind:
            return by_kind[kind]
        if DEFAULT_KIND in by_kind:
            return by_kind[DEFAULT_KIND]
        raise BackendError(
            BACKEND,
            f"task {task!r} has no row for object kind {kind!r} and no [{task}.default] row",
        )

    def merged(self, other: TaskTable) -> TaskTable:
        """This table with `other`'s rows replacing or adding rows of the same (task, kind)."""
        rows = {task: dict(by_kind) for task, by_kind in self.rows.items()}
        for task, by_kind in other.rows.items():
            rows.setdefault(task, {}).update(by_kind)
        return TaskTable(rows)


def _parts(where: str, value: object) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise BackendError(BACKEND, f"{where} must be a list of part names, got {value!r}")
    return tuple(value)


def _row(where: str, data: object) -> TaskRow:
    if not isinstance(data, dict):
        raise BackendError(BACKEND, f"{where} must be a table with prefer and avoid")
    unknown = sorted(set(data) - {"prefer", "avoid"})
    if unknown:
        raise BackendError(BACKEND, f"{where}: unknown keys {unknown}; valid: avoid, prefer")
    row = TaskRow(
        _parts(f"{where}.prefer", data.get("prefer", [])),
        _parts(f"{where}.avoid", data.get("avoid", [])),
    )
    both = sorted(set(row.prefer) & set(row.avoid))
    if both:
        raise BackendError(BACKEND, f"{where}: {both} both preferred and avoided")
    if not row.prefer:
        raise BackendError(BACKEND, f"{where}: prefer names no part")
    return row


def parse_table(data: Mapping[str, object], source: str) -> TaskTable:
    """Check a decoded TOML document and build the table; errors name `source` and the row."""
    rows: dict[str, dict[str, TaskRow]] = {}
    for task, by_kind in data.items():
        if not isinstance(by_kind, dict):
            raise BackendError(BACKEND, f"{source}: [{task}] must hold [{task}.KIND] rows")
        rows[task] = {
            kind: _row(f"{source}: [{task}.{kind}]", row) for kind, row in by_kind.items()
        }
    return TaskTable(rows)


def load_table_file(path: str | Path) -> TaskTable:
    """A user's table file, checked."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise BackendError(BACKEND, f"cannot read task table {str(path)!r}: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise BackendError(BACKEND, f"task table {str(path)!r} is not valid TOML: {e}") from e
    return parse_table(data, str(path))


def builtin_table() -> TaskTable:
    """The table shipped in the package (`gracelang/criteria/intention/tasks.toml`)."""
    text = resources.files(__package__).joinpath("tasks.toml").read_text(encoding="utf-8")
    return parse_table(tomllib.loads(text), "tasks.toml")


def task_table(extra: str | Path | None = None) -> TaskTable:
    """The built-in table, with the rows of the user file `extra` merged over it if given."""
    table = builtin_table()
    return table.merged(load_table_file(extra)) if extra else table
