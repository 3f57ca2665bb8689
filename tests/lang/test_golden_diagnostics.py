"""Golden tests: every invalid fixture renders exactly its `.expected` diagnostics.

Regenerate after an intended change of wording with `GRACE_UPDATE_GOLDEN=1 pytest tests/lang`,
then read the diff: the fixtures are the specification of what users see.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from gracelang.compiler import analyze_file
from gracelang.lang.diagnostics import render_all

FIXTURES = Path(__file__).parent / "fixtures"
CASES = sorted(p.name for p in FIXTURES.glob("*__*.grace"))
UPDATE = os.environ.get("GRACE_UPDATE_GOLDEN") == "1"


def render(name: str, monkeypatch: pytest.MonkeyPatch) -> tuple[str, bool]:
    monkeypatch.chdir(FIXTURES)
    analysis = analyze_file(name)
    return render_all(analysis.diagnostics, analysis.sources) + "\n", analysis.ok


@pytest.mark.parametrize("name", CASES)
def test_fixture_renders_expected_diagnostics(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    rendered, ok = render(name, monkeypatch)
    expected_path = FIXTURES / (name.removesuffix(".grace") + ".expected")
    if UPDATE:
        expected_path.write_text(rendered, encoding="utf-8")
    assert rendered == expected_path.read_text(encoding="utf-8")
    assert ok == name.endswith("__warning.grace")


def test_every_fixture_has_expected_output() -> None:
    expected = {p.name.removesuffix(".expected") for p in FIXTURES.glob("*.expected")}
    assert expected == {name.removesuffix(".grace") for name in CASES}


@pytest.mark.parametrize("name", ["valid_full.grace", "valid_shared.grace", "cycle_b.grace"])
def test_valid_fixtures_compile_without_diagnostics(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(FIXTURES)
    analysis = analyze_file(name)
    if name == "cycle_b.grace":  # valid alone? no: it closes the cycle through cycle_a
        assert not analysis.ok
        return
    assert analysis.ok, render_all(analysis.diagnostics, analysis.sources)
    assert analysis.diagnostics == ()
