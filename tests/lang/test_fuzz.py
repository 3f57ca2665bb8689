"""No input ever ends in a traceback: mutated rule files give a spec or diagnostics, nothing else.

Mutations are taken from the shipped rules and the fixtures: characters deleted, duplicated,
replaced by tokens of the language or by arbitrary text, lines swapped or dropped. `use`
resolves in a copy of the rules beside special files (a named pipe, a link to /dev/zero, a
folder, an oversized file), which must give diagnostics and never block. Every diagnostic must
survive the JSON round trip and point inside the source it names.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from gracelang.compiler import Analysis, analyze_source
from gracelang.lang.ast import Span
from gracelang.lang.diagnostics import Diagnostic, diagnostics_json, render_all
from gracelang.lang.source_file import MAX_SOURCE_BYTES

ROOT = Path(__file__).parents[2]
SEEDS = [p.read_text(encoding="utf-8") for p in sorted((ROOT / "rules").glob("*.grace"))]
SEEDS += [
    p.read_text(encoding="utf-8")
    for p in sorted((ROOT / "tests/lang/fixtures").glob("*.grace"))
    if p.name != "not_utf8__invalid.grace"
]
TOKENS = [
    "criterion",
    "priority",
    "use",
    "optimize",
    "hierarchy",
    "and",
    "=",
    "(",
    ")",
    ",",
    ":",
    ".",
    '"',
    "#",
    "\n",
    "1",
    "-2.5e3",
    "mm",
    "deg",
    "true",
    '"x.grace"',
    "\t",
    "\\",
    "é",
    "\x00",
    "priority 1:",
    "stability.net()",
    "9" * 30,
    "1e999",
    "\u2028",
    "\r",
    "require",
    "when",
    "or",
    ">=",
    ">= 0.9",
    'task = "use"',
    'kind = "knife"',
    'part = "handle"',
    ' when task = "handover"',
]
# `use` lines inserted between statements: the special files of `base_dir`, and a real one.
USES = [
    f'use "{name}"'
    for name in (
        "pipe.grace",
        "zero.grace",
        "folder",
        "big.grace",
        "/dev/zero",
        "/",
        "common.grace",
    )
]


@pytest.fixture(scope="module")
def base_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The shipped rules (what the seeds' `use` statements name) beside special files."""
    folder = tmp_path_factory.mktemp("fuzz_use")
    for rule in (ROOT / "rules").glob("*.grace"):
        shutil.copy(rule, folder)
    (folder / "folder").mkdir()
    (folder / "big.grace").write_bytes(b"#" * MAX_SOURCE_BYTES + b"\n")
    if hasattr(os, "mkfifo"):
        os.mkfifo(folder / "pipe.grace")
        os.symlink("/dev/zero", folder / "zero.grace")
    return folder


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(["delete", "insert", "replace", "lines", "use"]))
        at = draw(st.integers(0, len(text)))
        if kind == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 12)) :]
        elif kind in ("insert", "replace"):
            piece = draw(st.one_of(st.sampled_from(TOKENS), st.text(max_size=6)))
            cut = draw(st.integers(0, 4)) if kind == "replace" else 0
            text = text[:at] + piece + text[at + cut :]
        elif kind == "use":
            lines = text.split("\n")
            lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(USES)))
            text = "\n".join(lines)
        else:
            lines = text.splitlines()
            if len(lines) > 1:
                i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
                lines[i], lines[j] = lines[j], lines[i]
                if draw(st.booleans()):
                    del lines[i]
            text = "\n".join(lines)
    return text


@pytest.mark.timeout(600)  # a `use` that blocks on the pipe fails instead of hanging
@settings(
    max_examples=int(os.environ.get("GRACE_FUZZ_EXAMPLES", "3000")),
    deadline=None,
    derandomize=os.environ.get("CI") == "true",  # fixed inputs in CI, fresh ones locally
    suppress_health_check=[HealthCheck.too_slow],
)
@given(mutated())
@example('use "\x00cycle_b.grace"\npriority 1: stable\n')
@example('use ""\ncriterion s = stability.net()\npriority 1: s\n')
@example('use "."\ncriterion s = stability.net()\npriority 1: s\n')
@example('use "pipe.grace"\nuse "zero.grace"\nuse "big.grace"\nuse "folder"\npriority 1: s\n')
@example("# \u2028\ncriterion s = stability.nett()\npriority 1: s\n")
def test_mutated_sources_never_raise(base_dir: Path, text: str) -> None:
    analysis = analyze_source(text, "fuzz.grace", base_dir=base_dir)
    rendered = render_all(analysis.diagnostics, analysis.sources)
    if analysis.spec is None:
        assert any(d.severity == "error" for d in analysis.diagnostics), text
        assert "error:" in rendered
    else:
        assert analysis.spec.n_levels >= 1
    assert_json_round_trip(analysis)
    for diagnostic in analysis.diagnostics:
        assert_within(diagnostic.span, analysis.sources[diagnostic.path])


def assert_json_round_trip(analysis: Analysis) -> None:
    document = diagnostics_json([("fuzz.grace", analysis.ok, analysis.diagnostics)])
    again = json.loads(json.dumps(document, ensure_ascii=False))
    diagnostics = [Diagnostic.from_dict(d) for d in again["files"][0]["diagnostics"]]
    assert tuple(diagnostics) == analysis.diagnostics


def assert_within(span: Span, source: str) -> None:
    """The span starts on a row of `source` (rows end at "\n", as the parser counts them), at
    most one column past its end, and ends after it starts."""
    rows = source.split("\n")
    assert 1 <= span.line <= len(rows), (span, len(rows))
    assert 1 <= span.column <= len(rows[span.line - 1]) + 1, (span, rows[span.line - 1])
    assert (span.end_line, span.end_column) > (span.line, span.column), span
    assert span.end_line <= len(rows), (span, len(rows))
