"""Hover and go to definition through a real client."""

from __future__ import annotations

from pathlib import Path

import pytest
from lsp_harness import Session, position_of
from lsprotocol import types

from gracelang.compiler.frontend import default_backends
from gracelang.schema.methods import METHODS

RULES = """\
hierarchy demo
use "common.grace"
# a comment
criterion near = intention.region(task = "use", radius = 3 cm)
priority 1: stable and near
priority 2: reachable
optimize grace(samples = 20, sigma_rotation = 5 deg)
"""


@pytest.fixture
def opened(session: Session, workspace: Path) -> str:
    uri = (workspace / "demo.grace").as_uri()
    assert list(session.open(uri, RULES).diagnostics) == []
    return uri


def hover_text(session: Session, uri: str, needle: str, after: int = 1) -> str:
    answer = session.hover(uri, *position_of(RULES, needle, after))
    assert answer is not None, needle
    assert isinstance(answer.contents, types.MarkupContent)
    return answer.contents.value


def test_hover_on_a_backend_shows_its_doc_and_parameter_table(
    session: Session, opened: str
) -> None:
    text = hover_text(session, opened, "intention.region", after=12)
    schema = default_backends().schema("intention.region")
    assert schema is not None
    assert schema.doc in text
    rows = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line]
    assert [row.split(" | ")[0].strip("| ") for row in rows[1:]] == schema.param_names


def test_hover_on_a_parameter_shows_kind_unit_default_and_range(
    session: Session, opened: str
) -> None:
    text = hover_text(session, opened, "radius")
    schema = default_backends().schema("intention.region")
    param = schema.param("radius") if schema else None
    assert param is not None and param.doc in text
    assert "length [m]" in text and f"{param.default:g} m" in text
    assert "cm" in text and "mm" in text  # the units it takes
    assert "0 m .. 0.5 m" in text or f"{param.high:g}" in text


def test_hover_on_an_optimize_method_and_its_parameter(session: Session, opened: str) -> None:
    method = hover_text(session, opened, "grace(")
    assert METHODS["grace"].doc in method and "sigma_rotation" in method
    text = hover_text(session, opened, "sigma_rotation")
    param = METHODS["grace"].param("sigma_rotation")
    assert param is not None and param.doc in text and "angle [rad]" in text


def test_hover_on_a_criterion_in_a_priority_shows_its_declaration(
    session: Session, opened: str
) -> None:
    local = hover_text(session, opened, "and near", after=5)
    assert 'criterion near = intention.region(task = "use", radius = 3 cm)' in local
    imported = hover_text(session, opened, "stable and")
    assert "criterion stable    = stability.net()" in imported and "common.grace" in imported


def test_hover_the_range_is_the_word(session: Session, opened: str) -> None:
    answer = session.hover(opened, *position_of(RULES, "radius", 3))
    line, character = position_of(RULES, "radius")
    assert answer is not None and answer.range == types.Range(
        types.Position(line, character), types.Position(line, character + len("radius"))
    )


def test_no_hover_on_comments_keywords_or_past_the_end(session: Session, opened: str) -> None:
    assert session.hover(opened, *position_of(RULES, "a comment", 2)) is None
    assert session.hover(opened, *position_of(RULES, "priority", 2)) is None
    assert session.hover(opened, 40, 0) is None


def test_hover_while_the_file_does_not_parse_uses_the_last_good_parse(
    session: Session, opened: str
) -> None:
    broken = RULES.replace("priority 2: reachable", "priority 2: reachable and")
    assert any(d.code == "syntax" for d in session.change(opened, broken, 2).diagnostics)
    answer = session.hover(opened, *position_of(broken, "radius", 1))
    assert answer is not None and isinstance(answer.contents, types.MarkupContent)
    assert "length [m]" in answer.contents.value
    moved = "# a new first line\n" + broken  # the last good parse no longer matches the text here
    session.change(opened, moved, 3)
    assert session.hover(opened, *position_of(broken, "radius", 1)) is None


def test_definition_of_a_local_criterion(session: Session, opened: str) -> None:
    where = session.definition(opened, *position_of(RULES, "near\n", 1))
    assert isinstance(where, types.Location) and where.uri == opened
    line, character = position_of(RULES, "near =")
    assert where.range.start == types.Position(line, character)


def test_definition_across_use(session: Session, opened: str, workspace: Path) -> None:
    where = session.definition(opened, *position_of(RULES, "reachable", 2))
    assert isinstance(where, types.Location)
    assert where.uri == (workspace / "common.grace").as_uri()
    common = (workspace / "common.grace").read_text(encoding="utf-8")
    line, character = position_of(common, "reachable =")
    assert where.range == types.Range(
        types.Position(line, character), types.Position(line, character + len("reachable"))
    )


def test_definition_of_a_use_path_is_the_file(
    session: Session, opened: str, workspace: Path
) -> None:
    where = session.definition(opened, *position_of(RULES, "common.grace", 2))
    assert isinstance(where, types.Location)
    assert where.uri == (workspace / "common.grace").as_uri()


@pytest.mark.parametrize("encoding", ["utf-16", "utf-32"])
def test_positions_count_in_the_negotiated_encoding(workspace: Path, encoding: str) -> None:
    """A character outside the BMP is two UTF-16 units and one UTF-32 unit."""
    live = Session(workspace, encodings=[encoding])
    try:
        assert live.initialize_result.capabilities.position_encoding == encoding
        text = 'criterion near = intention.region(task = "𝄞", radius = 3 cm)\npriority 1: near\n'
        uri = (workspace / "wide.grace").as_uri()
        live.open(uri, text)
        code_points = text.index("radius")
        character = code_points + (1 if encoding == "utf-16" else 0)
        answer = live.hover(uri, 0, character + 1)
        assert answer is not None and answer.range is not None
        assert answer.range.start.character == character
    finally:
        live.close()
