"""The task-to-parts table: shipped data, wildcard rows, user files merged over it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from intent_testkit import stick_context, top_down_grasps

from gracelang.criteria.intention import RegionIntention, TaskRow, task_table
from gracelang.criteria.intention.table import PART_NAMES, builtin_table
from gracelang.errors import BackendError

KINDS = (
    "mug",
    "pan",
    "spatula",
    "scissors",
    "fork",
    "knife",
    "spoon",
    "wooden_spoon",
    "bowl",
    "bottle",
    "can",
    "box",
    "screwdriver",
)


def test_builtin_table_covers_every_kind_for_use_and_handover() -> None:
    table = builtin_table()
    assert set(table.tasks) >= {"use", "handover"}
    for task in ("use", "handover"):
        for kind in (*KINDS, "default"):
            row = table.rows[task][kind]
            assert set(row.prefer) | set(row.avoid) <= {*PART_NAMES, "*"}


@pytest.mark.parametrize("kind", ["spatula", "pan", "scissors", "fork", "knife", "screwdriver"])
def test_use_holds_the_handle_and_handover_leaves_it(kind: str) -> None:
    table = builtin_table()
    assert "handle" in table.row("use", kind).prefer
    assert "handle" in table.row("handover", kind).avoid


def test_wildcard_masks() -> None:
    names = ("handle", "blade", "rim")
    prefer, avoid = TaskRow(prefer=("*",), avoid=("handle",)).masks(names)
    assert prefer.tolist() == [False, True, True] and avoid.tolist() == [True, False, False]
    prefer, avoid = TaskRow(prefer=("handle",), avoid=("*",)).masks(names)
    assert prefer.tolist() == [True, False, False] and avoid.tolist() == [False, True, True]
    prefer, avoid = TaskRow(prefer=("blade",), avoid=()).masks(names)
    assert prefer.tolist() == [False, True, False] and not avoid.any()


def test_unknown_kind_falls_back_to_default_row() -> None:
    table = builtin_table()
    assert table.row("use", "teapot") == table.rows["use"]["default"]
    assert table.row("handover", None) == table.rows["handover"]["default"]


def test_user_file_adds_a_task_and_replaces_a_row(tmp_path: Path) -> None:
    path = tmp_path / "mine.toml"
    path.write_text(
        '[cut.knife]\nprefer = ["handle"]\navoid = ["blade"]\n'
        '[handover.knife]\nprefer = ["handle"]\navoid = ["blade"]\n'
    )
    table = task_table(path)
    assert table.row("cut", "knife").prefer == ("handle",)
    assert table.row("handover", "knife").prefer == ("handle",)  # replaced
    assert table.row("handover", "fork") == builtin_table().row("handover", "fork")  # kept
    # and the criterion uses it through its `table` parameter
    crit = RegionIntention(task="handover", table=str(path))
    p = torch.sigmoid(crit.logits(top_down_grasps(np.array([-0.05, 0.05])), stick_context()))
    assert p[0] > 0.99 and p[1] < 0.01  # the user's row now prefers the handle


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[use.knife]\nprefer = "handle"\n', "must be a list"),
        ('[use.knife]\nprefer = ["handle"]\navoid = ["handle"]\n', "both preferred and avoided"),
        ('[use.knife]\nprefer = ["handle"]\nforbid = ["blade"]\n', "unknown keys"),
        ('[use.knife]\navoid = ["blade"]\n', "prefer names no part"),
        ("use = 3\n", "must hold"),
        ("[use.knife\n", "not valid TOML"),
    ],
)
def test_bad_user_tables_are_reported_with_the_row(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(BackendError, match=message):
        task_table(path)


def test_missing_user_table_file() -> None:
    with pytest.raises(BackendError, match="cannot read task table"):
        task_table("/nonexistent/tasks.toml")
