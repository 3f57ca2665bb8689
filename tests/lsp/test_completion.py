"""Completion at cursor positions, on text that parses and on text being typed."""

from __future__ import annotations

from pathlib import Path

from lsp_harness import Session
from lsprotocol import types

from gracelang.compiler.frontend import default_backends
from gracelang.schema.methods import METHODS
from gracelang.schema.units import units_of


def complete_end(session: Session, workspace: Path, text: str) -> list[types.CompletionItem]:
    """Completion at the end of `text`, opened as a new document beside the shipped rules."""
    uri = (workspace / "typing.grace").as_uri()
    session.open(uri, text)
    lines = text.split("\n")
    return session.completion(uri, len(lines) - 1, len(lines[-1]))


def labels(items: list[types.CompletionItem]) -> list[str]:
    return [item.label for item in items]


def test_backends_after_the_equals_sign(session: Session, workspace: Path) -> None:
    items = complete_end(session, workspace, "criterion clear = ")
    assert labels(items) == list(default_backends().names())


def test_a_dotted_backend_replaces_the_whole_dotted_prefix(
    session: Session, workspace: Path
) -> None:
    items = complete_end(session, workspace, "criterion clear = collision.b")
    boxes = next(i for i in items if i.label == "collision.boxes")
    assert isinstance(boxes.text_edit, types.TextEdit)
    assert boxes.text_edit.range.start == types.Position(0, len("criterion clear = "))
    assert boxes.text_edit.new_text == "collision.boxes"


def test_parameters_not_yet_given(session: Session, workspace: Path) -> None:
    schema = default_backends().schema("collision.boxes")
    assert schema is not None
    given = schema.param_names[0]
    items = complete_end(session, workspace, f"criterion c = collision.boxes({given} = 1 mm, ")
    assert labels(items) == schema.param_names[1:]
    assert items[0].insert_text == f"{schema.param_names[1]} = "


def test_parameters_on_a_continuation_line(session: Session, workspace: Path) -> None:
    schema = default_backends().schema("execution.reach")
    assert schema is not None
    text = "criterion r = execution.reach(omega_min = 0.001,\n                              "
    assert set(labels(complete_end(session, workspace, text))) == set(schema.param_names) - {
        "omega_min"
    }


def test_units_after_a_number_for_a_length_or_angle(session: Session, workspace: Path) -> None:
    length = complete_end(session, workspace, "criterion c = collision.boxes(clearance = 2.5 ")
    assert labels(length) == units_of("length")
    angle = complete_end(session, workspace, "optimize grace(sigma_rotation = 5 d")
    assert labels(angle) == units_of("angle")
    assert complete_end(session, workspace, "optimize grace(samples = 5 ") == []


def test_values_of_booleans_and_choices(session: Session, workspace: Path) -> None:
    assert labels(complete_end(session, workspace, "optimize grace(adaptive = ")) == [
        "true",
        "false",
    ]
    bound = METHODS["grace"].param("lower_bound")
    assert bound is not None
    choices = labels(complete_end(session, workspace, "optimize grace(lower_bound = "))
    assert choices == [f'"{c}"' for c in bound.choices]


def test_methods_after_optimize(session: Session, workspace: Path) -> None:
    assert labels(complete_end(session, workspace, "optimize ")) == list(METHODS)
    items = complete_end(session, workspace, "optimize gr")
    assert "grace" in labels(items)


def test_method_parameters(session: Session, workspace: Path) -> None:
    items = complete_end(session, workspace, "optimize es(samples = 10, ")
    assert labels(items) == [p for p in METHODS["es"].param_names if p != "samples"]


def test_criterion_names_after_priority_and_after_and(session: Session, workspace: Path) -> None:
    head = 'use "common.grace"\ncriterion near = intention.region()\n'
    first = labels(complete_end(session, workspace, head + "priority 1: "))
    # local and from common.grace
    assert set(first) == {"near", "stable", "reachable", "clear", "arm_clear"}
    after_and = labels(complete_end(session, workspace, head + "priority 1: near and "))
    assert set(after_and) == {"stable", "reachable", "clear", "arm_clear"}  # not `near` again


def test_and_after_a_criterion_name(session: Session, workspace: Path) -> None:
    head = "criterion near = intention.region()\n"
    assert labels(complete_end(session, workspace, head + "priority 1: near ")) == ["and", "when"]


def test_keywords_at_a_line_start(session: Session, workspace: Path) -> None:
    items = complete_end(session, workspace, "hierarchy x\ncri")
    assert {"criterion", "priority", "use", "optimize"} <= set(labels(items))
    assert all(i.kind == types.CompletionItemKind.Keyword for i in items)


def test_nothing_inside_a_comment_or_a_string(session: Session, workspace: Path) -> None:
    assert complete_end(session, workspace, "# criterion c = ") == []
    assert complete_end(session, workspace, 'criterion c = intention.region(task = "ha') == []


def test_files_after_use(session: Session, workspace: Path) -> None:
    names = labels(complete_end(session, workspace, 'use "'))
    assert "common.grace" in names and "typing.grace" not in names


def test_completion_in_a_file_that_no_longer_parses_keeps_used_criteria(
    session: Session, workspace: Path
) -> None:
    uri = (workspace / "typing.grace").as_uri()
    good = 'use "common.grace"\npriority 1: stable\n'
    session.open(uri, good)
    broken = good + "criterion x = stability.net(\npriority 2: "
    assert any(d.code == "syntax" for d in session.change(uri, broken, 2).diagnostics)
    items = session.completion(uri, 3, len("priority 2: "))
    assert {"reachable", "clear", "x"} <= set(labels(items))
    unused_first = [i.label for i in sorted(items, key=lambda i: i.sort_text or "")]
    assert unused_first[-1] == "stable"  # already in priority 1
