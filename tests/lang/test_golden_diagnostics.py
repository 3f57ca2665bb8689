"""Golden tests: every invalid fixture renders exactly its `.expected` diagnostics.

Regenerate after an intended change of wording with `GRACE_UPDATE_GOLDEN=1 pytest tests/lang`,
then read the diff: the fixtures are the specification of what users see. They are rendered
against the frozen schemas of `fixture_registry.py`, not the live registry, so that a new or
changed backend rewrites no fixture. Files that git cannot hold (an oversized file, a named
pipe) are made in a copy of the fixture folder by `SPECIAL_FILES`.
"""

from __future__ import annotations

import ast
import os
import re
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from fixture_registry import VOCABULARY, FixtureMethods, fixture_registry

import gracelang.lang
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
    return analyze_file(name, fixture_registry(), FixtureMethods(), VOCABULARY)


def render(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> tuple[str, bool]:
    folder = tmp_path / "fixtures"
    shutil.copytree(FIXTURES, folder)
    for file_name, make in SPECIAL_FILES.items():
        make(folder / file_name)
    analysis = analyze(name, folder, monkeypatch)
    codes = ", ".join(d.code for d in analysis.diagnostics)  # pinned too: JSON readers use them
    return render_all(analysis.diagnostics, analysis.sources) + f"\ncodes: {codes}\n", analysis.ok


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


# Codes written as templates in gracelang/lang, with every value the template takes.
TEMPLATES = {
    "duplicate-{word}": {"duplicate-hierarchy", "duplicate-optimize"},
    "unknown-{subject}": {"unknown-kind", "unknown-part"},
}


def emitted_codes() -> set[str]:
    """Every code gracelang/lang can emit: the third argument of each `sink.error(...)` /
    `sink.warning(...)` call and the first of each `Refused(...)`, read from the source."""
    codes: set[str] = set()
    for path in sorted(Path(gracelang.lang.__file__).parent.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            code = _code_argument(node)
            if isinstance(code, ast.Constant) and isinstance(code.value, str):
                codes.add(code.value)
            elif isinstance(code, ast.JoinedStr):
                template = _template(code)
                assert template in TEMPLATES, f"{path.name}: add {template!r} to TEMPLATES"
                codes |= TEMPLATES[template]
    return codes


def _template(code: ast.JoinedStr) -> str:
    """f"duplicate-{word}" as the string 'duplicate-{word}'."""
    return "".join(
        "{" + ast.unparse(part.value) + "}"
        if isinstance(part, ast.FormattedValue)
        else str(getattr(part, "value", ""))
        for part in code.values
    )


def _code_argument(node: ast.AST) -> ast.expr | None:
    if not isinstance(node, ast.Call):
        return None
    func = node.func
    if isinstance(func, ast.Attribute) and func.attr in ("error", "warning") and len(node.args) > 2:
        return node.args[2]
    if isinstance(func, ast.Name) and func.id == "Refused" and node.args:
        return node.args[0]
    return None


def fixture_codes() -> set[str]:
    found: set[str] = set()
    for path in FIXTURES.glob("*.expected"):
        line = path.read_text(encoding="utf-8").splitlines()[-1]
        assert line.startswith("codes: "), path.name
        found |= set(line.removeprefix("codes: ").split(", "))
    return found


def test_every_diagnostic_code_has_a_fixture() -> None:
    emitted = emitted_codes()
    assert {"syntax", "not-a-file", "duplicate-optimize", "unknown-method"} <= emitted
    assert emitted - fixture_codes() == set()
    assert fixture_codes() - emitted == set()  # no fixture pins a code that no longer exists


def test_every_diagnostic_code_is_documented() -> None:
    text = (FIXTURES.parents[2] / "docs" / "language.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"^\| `([a-z0-9-]+)` \| (?:error|warning) \|", text, re.M))
    assert documented == emitted_codes()
