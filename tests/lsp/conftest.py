"""Fixtures of the language-server tests: a live session and a folder of rule files."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest
from lsp_harness import Session

ROOT = Path(__file__).parents[2]


@pytest.fixture
def workspace(tmp_path: Path) -> Path:
    """A copy of the shipped rules (so that `use "common.grace"` resolves), writable."""
    for path in (ROOT / "rules").glob("*.grace"):
        shutil.copy(path, tmp_path / path.name)
    return tmp_path


@pytest.fixture
def session(workspace: Path) -> Iterator[Session]:
    live = Session(workspace)
    yield live
    live.close()
