"""The server never crashes on mutated documents (a few hundred by default, 10,000 slow)."""

from __future__ import annotations

import os
from pathlib import Path

import lsp_fuzz
import pytest
from lsp_harness import Session


@pytest.fixture(scope="module")
def special() -> bool:
    return lsp_fuzz.special_files_refused()


def test_mutated_documents_never_crash_the_server(session: Session, workspace: Path) -> None:
    counts = lsp_fuzz.run(session, workspace, 200, seed=0, special=False)
    assert counts["documents"] == 200
    assert counts["hover"] + counts["completion"] + counts["definition"] == 600
    assert counts["completion answered"] > 0 and counts["hover answered"] > 0


def test_special_files_in_use_never_crash_the_server(
    session: Session, workspace: Path, special: bool
) -> None:
    if not special:
        pytest.skip("this loader reads special files without bound")
    counts = lsp_fuzz.run(session, workspace, 100, seed=1, special=True)
    assert counts["documents"] == 100


@pytest.mark.slow
def test_ten_thousand_mutated_documents(session: Session, workspace: Path, special: bool) -> None:
    documents = int(os.environ.get("GRACE_LSP_FUZZ", "10000"))
    counts = lsp_fuzz.run(session, workspace, documents, seed=2, special=special)
    print(dict(counts))
    assert counts["documents"] == documents
