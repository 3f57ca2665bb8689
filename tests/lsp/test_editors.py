"""The editor files: the TextMate grammar is valid, its regexes compile and match the language,
and the VS Code extension's manifest points at files that exist."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from gracelang.compiler.frontend import default_backends
from gracelang.lsp.completion import KEYWORDS
from gracelang.schema.units import UNITS

EDITORS = Path(__file__).parents[2] / "editors"
GRAMMAR = json.loads((EDITORS / "grace.tmLanguage.json").read_text(encoding="utf-8"))
VSCODE = EDITORS / "vscode"
MANIFEST = json.loads((VSCODE / "package.json").read_text(encoding="utf-8"))


def rules(node: object) -> Iterator[dict]:
    """Every rule of the grammar (top level, repository and nested patterns)."""
    if isinstance(node, dict):
        if any(key in node for key in ("match", "begin")):
            yield node
        for value in node.values():
            yield from rules(value)
    elif isinstance(node, list):
        for value in node:
            yield from rules(value)


def regex(name: str) -> re.Pattern[str]:
    return re.compile(GRAMMAR["repository"][name]["match"])


def scopes(text: str) -> dict[str, str]:
    """A one-rule-at-a-time reading of `text` by the grammar's top-level order, enough to test
    which scope each word gets (TextMate reads line by line, hence re.M, and takes the earliest
    match, ties by order)."""
    order = [p["include"].lstrip("#") for p in GRAMMAR["patterns"]]
    found: dict[str, str] = {}
    at = 0
    while at < len(text):
        best = None
        for name in order:
            rule = GRAMMAR["repository"][name]
            for sub in [rule] if "match" in rule or "begin" in rule else rule["patterns"]:
                m = re.compile(sub.get("match") or sub["begin"], re.M).search(text, at)
                if m and m.end() > m.start() and (best is None or m.start() < best[0].start()):
                    best = (m, sub)
        if best is None:
            break
        m, sub = best
        if "begin" in sub:  # a region: from `begin` to the first `end` after it
            end = re.compile(sub["end"], re.M).search(text, m.end())
            stop = end.end() if end else len(text)
            found[text[m.start() : stop]] = sub["name"]
            at = stop
            continue
        for group, capture in sub.get("captures", {}).items():
            if m.group(int(group)):
                found[m.group(int(group))] = capture["name"]
        if "name" in sub:
            found.setdefault(m.group(), sub["name"])
        at = m.end()
    return found


def test_every_regex_compiles() -> None:
    patterns = [r.get("match") or r.get("begin") for r in rules(GRAMMAR["repository"])]
    patterns += [r["end"] for r in rules(GRAMMAR["repository"]) if "end" in r]
    assert len(patterns) > 10
    for pattern in patterns:
        re.compile(pattern)  # Oniguruma syntax, but these use only what Python's re shares


def test_includes_name_rules_that_exist() -> None:
    for include in GRAMMAR["patterns"]:
        assert include["include"].lstrip("#") in GRAMMAR["repository"]


def test_keywords_units_and_backends_are_matched() -> None:
    keyword = re.compile(GRAMMAR["repository"]["keyword"]["patterns"][0]["match"])
    assert all(keyword.fullmatch(k) for k in KEYWORDS)
    number = regex("number")
    for unit in UNITS:
        m = number.fullmatch(f"2.5 {unit}")
        assert m is not None and m.group(2) == unit
    assert all(regex("backend").fullmatch(name) for name in default_backends().names())


def test_a_rule_file_gets_the_expected_scopes() -> None:
    line = 'criterion clear = collision.boxes(clearance = 2.5 mm, task = "x") # note\n'
    found = scopes(line + "priority 1: clear and stable\noptimize grace(adaptive = true)\n")
    assert found["criterion"].startswith("keyword.control")
    assert found["clear"] == "entity.name.variable.criterion.grace"
    assert found["collision.boxes"] == "support.function.backend.grace"
    assert found["clearance"] == "variable.parameter.grace"
    assert found["2.5"] == "constant.numeric.grace" and found["mm"] == "keyword.other.unit.grace"
    assert found['"x"'] == "string.quoted.double.grace"
    assert found["# note"] == "comment.line.number-sign.grace"
    assert found["1"] == "constant.numeric.integer.priority.grace"
    assert found["and"] == "keyword.operator.logical.and.grace"
    assert found["grace"] == "entity.name.function.method.grace"
    assert found["true"] == "constant.language.boolean.grace"


def test_thresholds_conditions_and_requirements_get_their_scopes() -> None:
    text = (
        'priority 2: reach >= 0.9 and clear when task = "use" or kind = "knife"\n'
        'require handle_free >= 0.98 when part = "handle"\n'
    )
    found = scopes(text)
    assert found[">="] == "keyword.operator.comparison.grace"
    assert found["0.9"] == found["0.98"] == "constant.numeric.threshold.grace"
    assert found["when"] == "keyword.control.grace"
    assert found["task"] == found["kind"] == found["part"] == "variable.language.context.grace"
    assert found["or"] == "keyword.operator.logical.or.grace"
    assert found["require"] == "keyword.control.require.grace"
    assert found["handle_free"] == "variable.other.criterion.grace"
    assert found['"use"'] == "string.quoted.double.grace"


def test_the_extension_points_at_files_that_exist() -> None:
    assert (VSCODE / MANIFEST["main"]).is_file()
    (language,) = MANIFEST["contributes"]["languages"]
    assert language["extensions"] == [".grace"]
    configuration = json.loads((VSCODE / language["configuration"]).read_text(encoding="utf-8"))
    assert configuration["comments"]["lineComment"] == "#"
    (grammar,) = MANIFEST["contributes"]["grammars"]
    assert grammar["language"] == language["id"] and grammar["scopeName"] == GRAMMAR["scopeName"]
    shipped = (VSCODE / grammar["path"]).read_text(encoding="utf-8")
    assert shipped == (EDITORS / "grace.tmLanguage.json").read_text(encoding="utf-8")


def test_the_extension_starts_gracec_lsp_with_the_language_client() -> None:
    assert "vscode-languageclient" in MANIFEST["dependencies"]
    assert not (VSCODE / "node_modules").exists() or "node_modules/" in (
        VSCODE / ".gitignore"
    ).read_text(encoding="utf-8")
    script = (VSCODE / MANIFEST["main"]).read_text(encoding="utf-8")
    assert 'require("vscode-languageclient/node")' in script
    default = MANIFEST["contributes"]["configuration"]["properties"]["grace.server.command"]
    assert default["default"] == ["gracec", "lsp", "--stdio"]


@pytest.mark.parametrize("name", ["grace.tmLanguage.json", "vscode/package.json"])
def test_json_files_parse(name: str) -> None:
    json.loads((EDITORS / name).read_text(encoding="utf-8"))
