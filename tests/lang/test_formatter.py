"""The formatter: golden layouts, idempotence, comments kept, the same hierarchy after.

Golden cases are `fixtures/format/NAME.grace` → `NAME.expected`; regenerate after an intended
change of layout with `GRACE_UPDATE_GOLDEN=1 pytest tests/lang/test_formatter.py` and read the
diff. The property tests draw programs from `grace_programs.py` (shared with
`benchmarks/fuzz_language.py`, which runs many more).
"""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest
from grace_programs import comment_texts, fixed_registry, meaning, mutate, program
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gracelang.errors import GraceSyntaxError
from gracelang.lang.diagnostics import render_all
from gracelang.lang.formatter import format_source

ROOT = Path(__file__).parents[2]
FIXTURES = Path(__file__).parent / "fixtures"
GOLDEN = sorted((FIXTURES / "format").glob("*.grace"))
SHIPPED = sorted((ROOT / "rules").glob("*.grace")) + sorted(FIXTURES.glob("*.grace"))
UPDATE = os.environ.get("GRACE_UPDATE_GOLDEN") == "1"
REGISTRY = fixed_registry()
EXAMPLES = int(os.environ.get("GRACE_FMT_EXAMPLES", "150"))


def read(path: Path) -> str:
    return path.read_bytes().decode("utf-8")  # keeps \r\n, which read_text would translate


def assert_formats_faithfully(text: str) -> str:
    """Format `text` and check the laws; returns the output."""
    out = format_source(text)
    assert format_source(out) == out, "not idempotent"
    assert meaning(out, REGISTRY) == meaning(text, REGISTRY)
    assert comment_texts(out) == comment_texts(text)
    assert out == "" or (out.endswith("\n") and not out.endswith("\n\n"))
    assert "\n\n\n" not in out and not out.startswith("\n")
    return out


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.stem)
def test_golden_layout(path: Path) -> None:
    out = assert_formats_faithfully(read(path))
    expected = path.with_suffix(".expected")
    if UPDATE:
        expected.write_bytes(out.encode("utf-8"))
    assert out == read(expected)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_shipped_files_format_faithfully(path: Path) -> None:
    try:
        text = read(path)
    except UnicodeDecodeError:
        pytest.skip("not UTF-8: the command's business (tests/test_cli_fmt.py)")
    try:
        out = assert_formats_faithfully(text)
    except GraceSyntaxError as e:
        assert path.name.endswith("__invalid.grace") and e.diagnostics
        return
    if path.parent.name == "rules":
        assert out == text, f"{path} is not in the canonical layout: run gracec fmt on it"


def test_syntax_error_carries_the_parser_diagnostics() -> None:
    with pytest.raises(GraceSyntaxError) as caught:
        format_source("criterion s = stability.net(\npriority 1 s\n", "bad.grace")
    error = caught.value
    assert [d.code for d in error.diagnostics] == ["syntax", "syntax"]
    assert error.diagnostics[0].path == "bad.grace" and "bad.grace" in error.sources
    assert "bad.grace:2:12: error: unexpected name 's'" in render_all(
        error.diagnostics, error.sources
    )


def test_empty_and_comment_only_files() -> None:
    assert format_source("") == "" and format_source(" \n\n\t\n") == ""
    assert format_source("\n\n# only\n\n\n#  comments  \n\n") == "# only\n\n#  comments\n"


def test_crlf_becomes_lf_and_trailing_spaces_go() -> None:
    text = "criterion s = stability.net()   \r\n\r\n\r\npriority 1: s  # top \r\n"
    assert format_source(text) == "criterion s = stability.net()\n\npriority 1: s  # top\n"


def test_alignment_runs_end_at_blank_lines_and_other_statements() -> None:
    text = (
        "criterion a = stability.net()\n# about bb\ncriterion bb = stability.net()\n\n"
        "criterion ccc = stability.net()\npriority 1: a\ncriterion dddd = stability.net()\n"
    )
    assert format_source(text).splitlines() == [
        "criterion a  = stability.net()",
        "# about bb",
        "criterion bb = stability.net()",
        "",
        "criterion ccc = stability.net()",
        "",
        "priority 1: a",
        "",
        "criterion dddd = stability.net()",
    ]


def test_a_comment_between_arguments_puts_one_argument_a_line() -> None:
    text = "optimize grace(samples = 5, # few\n steps = 2, seed = 1)\n"
    assert format_source(text) == (
        "optimize grace(samples = 5,  # few\n               steps = 2,\n               seed = 1)\n"
    )


def test_strings_and_numbers_stay_as_written() -> None:
    text = 'use "a\\"b.grace"\ncriterion x = b.c(k = 1.50e+1cm, s = "\\t", t = .5, u = +3 deg)\n'
    assert format_source(text) == (
        'use "a\\"b.grace"\n\ncriterion x = b.c(k = 1.50e+1 cm, s = "\\t", t = .5, u = +3 deg)\n'
    )


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.randoms(use_true_random=False))
def test_generated_programs_format_faithfully(rng: random.Random) -> None:
    assert_formats_faithfully(program(rng))


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.randoms(use_true_random=False))
def test_mutated_programs_format_or_raise_syntax_error(rng: random.Random) -> None:
    text = mutate(rng, program(rng) if rng.random() < 0.7 else read(rng.choice(GOLDEN)))
    try:
        assert_formats_faithfully(text)
    except GraceSyntaxError as e:
        assert e.diagnostics and all(d.code == "syntax" for d in e.diagnostics)
