"""The language server on thresholds, conditions and requirements: completion, hover and
diagnostics, through a real client."""

from __future__ import annotations

from pathlib import Path

from lsp_harness import Session, position_of
from lsprotocol import types
from test_completion import complete_end, labels

from gracelang.compiler.vocabulary import default_vocabulary

HEAD = (
    "criterion stable = stability.net()\n"
    'criterion handover = intention.region(task = "handover")\n'
    'criterion handle_free = intention.region(task = "handover")\n'
)
RULES = (
    HEAD + "priority 1: stable\n"
    'priority 2: handover >= 0.9 when task = "handover" and kind = "knife"\n'
    'require handle_free >= 0.98 when part = "handle"\n'
)


def test_subjects_after_when_and_or_and_parentheses(session: Session, workspace: Path) -> None:
    for text in (
        "priority 2: handover when ",
        'priority 2: handover when task = "use" and ',
        'priority 2: handover when task = "use" or (',
        "criterion x = stability.net() when ",
        "require handle_free when ",
        "priority 2: handover when ta",
    ):
        items = complete_end(session, workspace, HEAD + text)
        assert labels(items) == ["task", "kind", "part"], text
        assert items[0].insert_text == "task = "


def test_values_after_a_subject(session: Session, workspace: Path) -> None:
    vocabulary = default_vocabulary()
    tasks = complete_end(session, workspace, HEAD + "priority 2: handover when task = ")
    assert labels(tasks) == [f'"{t}"' for t in vocabulary.tasks]
    kinds = complete_end(
        session, workspace, HEAD + 'priority 2: handover when task = "use" and kind = '
    )
    assert '"knife"' in labels(kinds) and labels(kinds) == [f'"{k}"' for k in vocabulary.kinds]
    parts = complete_end(session, workspace, HEAD + "require handle_free when part = ")
    assert '"handle"' in labels(parts)


def test_and_or_after_a_test(session: Session, workspace: Path) -> None:
    items = complete_end(session, workspace, HEAD + 'priority 2: handover when task = "use" ')
    assert labels(items) == ["and", "or"]


def test_criteria_after_require_and_when_after_a_name(session: Session, workspace: Path) -> None:
    names = labels(complete_end(session, workspace, HEAD + "priority 1: stable\nrequire "))
    assert set(names) == {"stable", "handover", "handle_free"}
    assert labels(complete_end(session, workspace, HEAD + "require handle_free ")) == ["when"]
    after = labels(complete_end(session, workspace, HEAD + "priority 2: handover >= 0.9 "))
    assert after == ["and", "when"]
    declared = labels(complete_end(session, workspace, "criterion s = stability.net() "))
    assert declared == ["when"]
    assert "require" in labels(complete_end(session, workspace, HEAD + "req"))


def test_a_criterion_named_in_a_requirement_is_used(session: Session, workspace: Path) -> None:
    text = HEAD + "priority 1: stable\nrequire handle_free\npriority 2: "
    items = complete_end(session, workspace, text)
    order = [i.label for i in sorted(items, key=lambda i: i.sort_text or "")]
    assert order[0] == "handover"  # the one criterion neither ranked nor required


def hover_text(session: Session, uri: str, needle: str, after: int = 1) -> str | None:
    answer = session.hover(uri, *position_of(RULES, needle, after))
    if answer is None:
        return None
    assert isinstance(answer.contents, types.MarkupContent)
    return answer.contents.value


def test_hover_on_thresholds_subjects_values_and_keywords(
    session: Session, workspace: Path
) -> None:
    uri = (workspace / "context.grace").as_uri()
    assert list(session.open(uri, RULES).diagnostics) == []
    threshold = hover_text(session, uri, "0.98")
    assert threshold is not None and "p > 0.98" in threshold and "3.892" in threshold
    subject = hover_text(session, uri, "kind =")
    assert subject is not None and "object's kind" in subject and "`knife`" in subject
    value = hover_text(session, uri, '"knife"', 2)
    assert value == '`kind = "knife"`: holds when the target is a knife'
    when = hover_text(session, uri, "when task")
    assert when is not None and when.startswith("**when**")
    require = hover_text(session, uri, "require")
    assert require is not None and "every returned grasp" in require
    declared = hover_text(session, uri, "handle_free >=", 2)
    assert declared is not None and "criterion handle_free" in declared


def test_diagnostics_of_conditions_are_published(session: Session, workspace: Path) -> None:
    uri = (workspace / "bad.grace").as_uri()
    text = HEAD + 'priority 1: stable when task = "handover" and task = "use"\nrequire ghost\n'
    published = session.open(uri, text)
    codes = {d.code for d in published.diagnostics}
    assert {"never-holds", "undeclared-criterion"} <= codes
