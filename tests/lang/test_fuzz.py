"""No input ever ends in a traceback: mutated rule files give a spec or diagnostics, nothing else.

Mutations are taken from the shipped rules and the fixtures: characters deleted, duplicated,
replaced by tokens of the language or by arbitrary text, lines swapped or dropped.
"""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from gracelang.compiler import analyze_source
from gracelang.lang.diagnostics import render_all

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
]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(st.sampled_from(["delete", "insert", "replace", "lines"]))
        at = draw(st.integers(0, len(text)))
        if kind == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 12)) :]
        elif kind in ("insert", "replace"):
            piece = draw(st.one_of(st.sampled_from(TOKENS), st.text(max_size=6)))
            cut = draw(st.integers(0, 4)) if kind == "replace" else 0
            text = text[:at] + piece + text[at + cut :]
        else:
            lines = text.splitlines()
            if len(lines) > 1:
                i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
                lines[i], lines[j] = lines[j], lines[i]
                if draw(st.booleans()):
                    del lines[i]
            text = "\n".join(lines)
    return text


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
def test_mutated_sources_never_raise(text: str) -> None:
    analysis = analyze_source(text, "fuzz.grace", base_dir=ROOT / "rules")
    rendered = render_all(analysis.diagnostics, analysis.sources)
    if analysis.spec is None:
        assert any(d.severity == "error" for d in analysis.diagnostics), text
        assert "error:" in rendered
    else:
        assert analysis.spec.n_levels >= 1
