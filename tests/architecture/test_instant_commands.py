"""The commands that only read text start without the numerical stack (docs/architecture.md).

Each runs in a fresh interpreter, as `gracec` does, and must not have imported torch, numba,
pinocchio or pybullet by the time it returns.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HEAVY = ("torch", "numba", "pinocchio", "pybullet", "coal", "casadi")
PROBE = """
import contextlib, io, json, sys
from gracelang.cli import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    code = main(sys.argv[1:])
print(json.dumps({"code": code, "loaded": [m for m in HEAVY if m in sys.modules]}))
"""

COMMANDS = [
    ["--help"],
    ["check", "rules/handover.grace", "rules/sec.grace", "rules/use.grace"],
    ["check", "tests/lang/fixtures/unknown_parameter__invalid.grace"],
    ["explain", "rules/handover.grace"],
    ["explain", "rules/handover.grace", "--emit", "ir"],
    ["explain", "rules/handover.grace", "--emit", "json"],
    ["backends"],
    ["backends", "execution.reach"],
    ["run", "--help"],
    ["fmt", "--check", "rules/handover.grace"],
    ["check", "--format", "json", "rules/sec.grace"],
    ["rank", "--help"],
    ["test", "--help"],
    ["view", "--help"],
    ["lsp", "--help"],
    ["rules"],
    ["robots"],
    ["robots", "panda", "--help"],
    ["check", "handover"],
    ["init", "--help"],
]


def heavy_modules_loaded(argv: list[str]) -> list[str]:
    """The numerical modules `gracec ARGV` imported, run in a fresh interpreter; it must end
    with exit code 0 or 1."""
    probe = f"HEAVY = {HEAVY!r}\n{PROBE}"
    done = subprocess.run(
        [sys.executable, "-c", probe, *argv], cwd=ROOT, capture_output=True, text=True, check=True
    )
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["code"] in (0, 1)
    return result["loaded"]


@pytest.mark.parametrize("argv", COMMANDS, ids=" ".join)
def test_command_imports_no_numerical_stack(argv: list[str]) -> None:
    assert heavy_modules_loaded(argv) == []


def test_init_imports_no_numerical_stack(tmp_path: Path) -> None:
    assert heavy_modules_loaded(["init", str(tmp_path / "rules")]) == []
    assert (tmp_path / "rules" / "handover.grace").is_file()
