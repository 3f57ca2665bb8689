"""Diagnostics as JSON data: the round trip, the counts, and the documented shape."""

from __future__ import annotations

import json
import re
from pathlib import Path

from gracelang.compiler import analyze_source
from gracelang.lang.ast import Span
from gracelang.lang.diagnostics import Diagnostic, diagnostics_json

DOCS = Path(__file__).parents[2] / "docs" / "language.md"
SOURCE = """criterion clear = collision.boxes(clearence = 2.5 mm)
criterion spare = collision.boxes(clearance = 0.003)
priority 1: clear
"""


def test_to_dict_round_trips_and_is_json() -> None:
    diagnostic = Diagnostic("a.grace", Span(2, 3, 2, 9), "warning", "missing-unit", "é", "")
    data = json.loads(json.dumps(diagnostic.to_dict()))
    assert Diagnostic.from_dict(data) == diagnostic
    assert (data["line"], data["column"], data["end_line"], data["end_column"]) == (2, 3, 2, 9)


def test_document_counts_errors_and_warnings_over_files() -> None:
    analysis = analyze_source(SOURCE, "x.grace")
    assert not analysis.ok
    doc = diagnostics_json([("x.grace", analysis.ok, analysis.diagnostics), ("y.grace", True, ())])
    codes = [d["code"] for d in doc["files"][0]["diagnostics"]]
    assert codes == ["unknown-parameter", "unused-criterion", "missing-unit"]
    assert (doc["errors"], doc["warnings"]) == (1, 2)
    assert doc["files"][1] == {"path": "y.grace", "ok": True, "diagnostics": []}


def test_documented_example_has_the_fields_produced() -> None:
    example = re.search(r"```json\n(.*?)```", DOCS.read_text(encoding="utf-8"), re.S)
    assert example is not None
    documented = json.loads(example.group(1))
    produced = diagnostics_json([("x.grace", False, analyze_source(SOURCE, "x.grace").diagnostics)])
    assert documented.keys() == produced.keys()
    assert documented["files"][0].keys() == produced["files"][0].keys()
    first = documented["files"][0]["diagnostics"][0]
    assert first.keys() == produced["files"][0]["diagnostics"][0].keys()
    assert documented["version"] == produced["version"]
