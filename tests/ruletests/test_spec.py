"""Rule-test files are read strictly: a bad key names the file, the case and what was expected."""

from __future__ import annotations

from pathlib import Path

import pytest

from gracelang.ruletests import RuleTestError, find_test_files, load_cases

ROOT = Path(__file__).parents[2]
GOOD = """
[[case]]
name = "a"
rules = "handover"
scene = "shelf"
seeds = [0, 1]
execute = false
expect = { level = 2, part = "body", part_share = 0.5 }
"""


def test_a_case_with_its_defaults_and_a_shipped_rules_name(tmp_path: Path) -> None:
    path = tmp_path / "t.toml"
    path.write_text(GOOD)
    (case,) = load_cases(path)
    assert case.rules == "handover" and case.seeds == (0, 1) and case.top == 10
    assert case.expect.level == 2 and case.expect.part_share == 0.5 and not case.fast


def test_rules_relative_to_the_test_file(tmp_path: Path) -> None:
    (tmp_path / "mine.grace").write_text("criterion s = stability.antipodal()\npriority 1: s\n")
    path = tmp_path / "t.toml"
    path.write_text(GOOD.replace('"handover"', '"mine.grace"'))
    assert load_cases(path)[0].rules == str(tmp_path / "mine.grace")


@pytest.mark.parametrize(
    ("edit", "where", "message"),
    [
        (('scene = "shelf"', ""), "case 1.scene", "a non-empty string"),
        (("seeds = [0, 1]", "seeds = [-1]"), "case 'a'.seeds", "integers ≥ 0"),
        (("execute = false", "execute = false\ncolour = 1"), "case 1.colour", "unknown key"),
        (("level = 2", "level = 2, successes = 3"), "case 'a'.expect.successes", "unknown"),
        (("level = 2", "min_successes = 3"), "case 'a'.expect.min_successes", "execute = true"),
        (("part_share = 0.5", "part_share = 2"), "case 'a'.expect.part_share", "[0, 1]"),
        (("[[case]]", "[[cases]]"), "cases", "expected [[case]]"),
        (('name = "a"', "name = "), "file", "not TOML"),
    ],
)
def test_bad_input_names_the_file_and_the_key(
    tmp_path: Path, edit: tuple[str, str], where: str, message: str
) -> None:
    path = tmp_path / "t.toml"
    path.write_text(GOOD.replace(*edit))
    with pytest.raises(RuleTestError) as raised:
        load_cases(path)
    assert str(raised.value).startswith(f"{path}: {where}: ") and message in str(raised.value)


def test_the_shipped_tests_are_found_and_read() -> None:
    files = find_test_files([ROOT / "rules" / "tests"])
    cases = [c for f in files for c in load_cases(f)]
    assert {f.stem for f in files} >= {"handover", "use", "sec"}
    assert any(c.fast for c in cases) and any(c.expect.min_successes for c in cases)
    with pytest.raises(RuleTestError, match="no such file"):
        find_test_files([ROOT / "rules" / "missing"])
