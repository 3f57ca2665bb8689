"""`gracec fmt` through `main(argv)`: exit codes, in-place rewrites, stdin, files left alone."""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from gracelang.cli import main

ROOT = Path(__file__).parents[1]
FORMAT = ROOT / "tests" / "lang" / "fixtures" / "format"
MESSY = (FORMAT / "spacing.grace").read_bytes()
TIDY = (FORMAT / "spacing.expected").read_bytes()


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    shutil.copy(ROOT / "rules" / "common.grace", tmp_path)
    (tmp_path / "messy.grace").write_bytes(MESSY)
    (tmp_path / "tidy.grace").write_bytes(TIDY)
    return tmp_path


def test_check_lists_files_that_would_change_and_writes_nothing(folder: Path) -> None:
    code, out, _ = run("fmt", "--check", str(folder / "messy.grace"), str(folder / "tidy.grace"))
    assert code == 1
    assert out == f"would reformat {folder / 'messy.grace'}\n"
    assert (folder / "messy.grace").read_bytes() == MESSY
    assert run("fmt", "--check", str(folder / "tidy.grace"))[0] == 0


def test_shipped_rules_are_canonical() -> None:
    code, out, err = run(
        "fmt", "--check", *sorted(str(p) for p in (ROOT / "rules").glob("*.grace"))
    )
    assert (code, out, err) == (0, "", "")


def test_rewrites_in_place_only_what_changes(folder: Path) -> None:
    os.chmod(folder / "messy.grace", 0o640)
    tidy_mtime = (folder / "tidy.grace").stat().st_mtime_ns
    code, out, _ = run("fmt", str(folder / "messy.grace"), str(folder / "tidy.grace"))
    assert code == 0 and out == f"reformatted {folder / 'messy.grace'}\n"
    assert (folder / "messy.grace").read_bytes() == TIDY
    assert (folder / "messy.grace").stat().st_mode & 0o777 == 0o640
    assert (folder / "tidy.grace").stat().st_mtime_ns == tidy_mtime
    assert sorted(p.name for p in folder.iterdir()) == ["common.grace", "messy.grace", "tidy.grace"]


def test_a_symlink_keeps_pointing_at_the_rewritten_file(folder: Path) -> None:
    (folder / "link.grace").symlink_to("messy.grace")
    assert run("fmt", str(folder / "link.grace"))[0] == 0
    assert (folder / "link.grace").is_symlink()
    assert (folder / "messy.grace").read_bytes() == TIDY


def test_diff_prints_a_unified_diff_and_writes_nothing(folder: Path) -> None:
    code, out, _ = run("fmt", "--diff", str(folder / "messy.grace"))
    assert code == 1
    assert out.startswith(f"--- {folder / 'messy.grace'}\n+++ {folder / 'messy.grace'} (formatted)")
    assert "-criterion  holds=intention.region(" in out
    assert "+criterion holds     = intention.region(" in out
    assert (folder / "messy.grace").read_bytes() == MESSY


def test_stdin_to_stdout(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO(MESSY.decode()))
    code, out, _ = run("fmt", "-")
    assert code == 0 and out == TIDY.decode()
    monkeypatch.setattr(sys, "stdin", io.StringIO(MESSY.decode()))
    assert run("fmt", "--check", "-") == (1, "would reformat <stdin>\n", "")


def test_unparsable_file_is_reported_and_left_untouched(folder: Path) -> None:
    bad = folder / "bad.grace"
    bad.write_text("criterion  s = stability.net(\npriority 1 s\n")
    before = bad.read_bytes()
    code, out, err = run("fmt", str(bad), str(folder / "messy.grace"))
    assert code == 1
    assert f"{bad}:2:12: error: unexpected name 's'; expected ':'" in err and "2 errors" in err
    assert bad.read_bytes() == before
    assert (folder / "messy.grace").read_bytes() == TIDY  # the other files are still formatted
    assert out == f"reformatted {folder / 'messy.grace'}\n"


def test_not_utf8_is_a_diagnostic(folder: Path) -> None:
    path = folder / "latin1.grace"
    path.write_bytes("# caf\xe9\npriority 1: s\n".encode("latin-1"))
    code, _, err = run("fmt", str(path))
    assert code == 1 and "is not UTF-8 text (byte 0xe9 at offset 5)" in err
    assert path.read_bytes() == "# caf\xe9\npriority 1: s\n".encode("latin-1")


@pytest.mark.parametrize("target", ["missing.grace", ".", "/dev/null"])
def test_missing_file_folder_or_special_file_is_a_usage_error(folder: Path, target: str) -> None:
    path = str(folder / target) if not target.startswith("/") else target
    code, out, err = run("fmt", path, str(folder / "messy.grace"))
    assert code == 2 and "Traceback" not in err
    assert err.startswith("gracec fmt: error: ") and path in err
    assert out == f"reformatted {folder / 'messy.grace'}\n"


def test_fmt_is_listed_in_help(capsys: pytest.CaptureFixture[str]) -> None:
    assert run("--help")[0] == 0
    assert "gracec fmt" in capsys.readouterr().out


def test_fmt_imports_no_numerical_stack() -> None:
    """`gracec fmt` reads text only: no torch, numpy, numba, pinocchio or pybullet."""
    script = (
        "import sys; from gracelang.cli import main\n"
        f"code = main(['fmt', '--check', {str(ROOT / 'rules' / 'sec.grace')!r}])\n"
        "heavy = {'torch', 'numpy', 'numba', 'pinocchio', 'pybullet'} & set(sys.modules)\n"
        "print(code, sorted(heavy))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == "0 []", done.stderr
