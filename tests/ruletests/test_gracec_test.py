"""`gracec test`: the shipped rules pass their tests, a file with its levels swapped fails one,
and the results come as a table and as JUnit XML."""

from __future__ import annotations

import io
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from gracelang.cli import main

ROOT = Path(__file__).parents[2]


def gracec(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    return main(list(argv), stdout=out, stderr=err), out.getvalue(), err.getvalue()


def test_the_fast_shipped_cases_pass_and_write_junit(tmp_path: Path) -> None:
    junit = tmp_path / "results.xml"
    code, out, err = gracec("test", "--fast", "--junit", str(junit), str(ROOT / "rules/tests"))
    assert code == 0, out + err
    assert "0 failed" in out.splitlines()[-2] and out.count("PASS") >= 3
    root = ET.parse(junit).getroot()
    assert root.tag == "testsuites" and root.get("failures") == "0"
    assert int(root.get("tests", "0")) >= 3 and root.findall(".//failure") == []


def test_a_rules_file_with_two_levels_swapped_fails_its_test(tmp_path: Path) -> None:
    """use.grace with the task above reachability: the pan is held by its out-of-reach handle."""
    shutil.copy(ROOT / "rules/common.grace", tmp_path)
    text = (ROOT / "rules/use.grace").read_text()
    swapped = text.replace("priority 2: reachable and clear and arm_clear", "priority 2: X")
    swapped = swapped.replace(
        "priority 3: by_handle", "priority 3: reachable and clear and arm_clear"
    )
    (tmp_path / "use.grace").write_text(swapped.replace("priority 2: X", "priority 2: by_handle"))
    cases = (ROOT / "rules/tests/use.toml").read_text().replace('"../use.grace"', '"use.grace"')
    (tmp_path / "use.toml").write_text(cases)
    code, out, _ = gracec("test", "--fast", "--junit", str(tmp_path / "r.xml"), str(tmp_path))
    assert code == 1
    assert "FAIL" in out and "the best grasp on 'body', got handle" in out
    failure = ET.parse(tmp_path / "r.xml").getroot().find(".//failure")
    assert failure is not None and "got handle" in failure.get("message", "")


def test_a_bad_test_file_is_a_usage_error(tmp_path: Path) -> None:
    (tmp_path / "t.toml").write_text("[[case]]\nname = 'x'\n")
    code, _, err = gracec("test", str(tmp_path / "t.toml"))
    assert code == 2 and "case 1.rules: a non-empty string is required" in err


@pytest.mark.slow
def test_every_shipped_rules_test_passes(tmp_path: Path) -> None:
    code, out, err = gracec("test", "--workers", "2", str(ROOT / "rules/tests"))
    assert code == 0, out + err
