"""Golden tests: every invalid fixture renders exactly its `.expected` diagnostics.

Regenerate after an intended change of wording with `GRACE_UPDATE_GOLDEN=1 pytest tests/lang`,
then read the diff: the fixtures are the specification of what users see. They are rendered
against the frozen schemas of `fixture_registry.py`, not the live registry, so that a new or
changed backend rewrites no fixture. Files that git cannot hold (an oversized file, a named
pipe) are made in a copy of the fixture folder by `SPECIAL_FILES`.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from fixture_registry import FixtureMethods, fixture_registry

from gracelang.compiler import analyze_file
from gracelang.lang.diagnostics import render_all
from gracelang.lang.source_file import MAX_SOURCE_BYTES

FIXTURES = Path(__file__).parent / "fixtures"
CASES = sorted(p.name for p in FIXTURES.glob("*__*.grace"))
UPDATE = os.environ.get("GRACE_UPDATE_GOLDEN") == "1"


def _oversized(path: Path) -> None:
    path.write_bytes(b"#" * MAX_SOURCE_BYTES + b"\n")


SPECIAL_FILES: dict[str, Callable[[Path], None]] = {
    "generated_oversized.grace": _oversized,
    "generated_pipe.grace": os.mkfifo if hasattr(os, "mkfifo") else lambda path: None,
}
POSIX_ONLY = {"special_device__invalid.grace", "use_pipe__invalid.grace"}


def analyze(name: str, folder: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.chdir(folder)
    return analyze_file(name, fixture_registry(), FixtureMethods())


def render(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[str, bool]:
    folder = tmp_path / "fixtures"
    shutil.copytree(FIXTURES, folder)
    for file_name, make in SPECIAL_FILES.items():
        make(folder / file_name)
    analysis = analyze(name, folder, monkeypatch)
    return render_all(analysis.diagnostics, analysis.sources) + "\n", analysis.ok


@pytest.mark.timeout(60)  # a read that blocks on the pipe fails instead of hanging
@pytest.mark.parametrize("name", CASES)
def test_fixture_renders_expected_diagnostics(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    if name in POSIX_ONLY and not hasattr(os, "mkfifo"):
        pytest.skip("needs POSIX special files")
    rendered, ok = render(name, tmp_path, monkeypatch)
    expected_path = FIXTURES / (name.removesuffix(".grace") + ".expected")
    if UPDATE:
        expected_path.write_text(rendered, encoding="utf-8")
    assert rendered == expected_path.read_text(encoding="utf-8")
    assert ok == name.endswith("__warning.grace")


def test_every_fixture_has_expected_output() -> None:
    expected = {p.name.removesuffix(".expected") for p in FIXTURES.glob("*.expected")}
    assert expected == {name.removesuffix(".grace") for name in CASES}


@pytest.mark.parametrize("name", ["valid_full.grace", "valid_shared.grace"])
def test_valid_fixtures_compile_without_diagnostics(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    analysis = analyze(name, FIXTURES, monkeypatch)
    assert analysis.ok, render_all(analysis.diagnostics, analysis.sources)
    assert analysis.diagnostics == ()


def test_cycle_b_alone_closes_the_cycle_through_cycle_a(monkeypatch: pytest.MonkeyPatch) -> None:
    analysis = analyze("cycle_b.grace", FIXTURES, monkeypatch)
    assert [d.code for d in analysis.diagnostics] == ["use-cycle"]
