"""The repository's text stands on its own and says what is, not how it came to be.

No file may point at the design notes kept outside the repository (`OUTSIDE_DOC`) or narrate
history with the phrases below; CHANGELOG.md is where history lives. Each hit is reported as
file:line.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
SELF = Path(__file__).resolve().relative_to(ROOT).as_posix()
EXEMPT = {"CHANGELOG.md", SELF}
OUTSIDE_DOC = "DESIGN" + ".md"  # spelled in two parts so that this file does not name it
FORBIDDEN = (
    OUTSIDE_DOC,
    "at the start of",
    "before this work",
    "as it always was",
    "after merging main",
    "the old executor",
)
SKIPPED_DIRS = {".git", ".venv", "runs", "bench", "__pycache__", "node_modules", "build", "dist"}


def repository_files(root: Path) -> list[str]:
    """Paths relative to `root`: git's tracked and untracked-but-not-ignored files, or a walk."""
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard", "-z"],
            cwd=root,
            capture_output=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return sorted(_walk(root))
    return sorted(name for name in listed.decode("utf-8", "replace").split("\0") if name)


def _walk(root: Path) -> list[str]:
    found = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in SKIPPED_DIRS and not d.endswith(".egg-info")]
        found += [(Path(folder) / f).relative_to(root).as_posix() for f in files]
    return found


def text_of(path: Path) -> str | None:
    """The file's text, or None for a binary file (a NUL byte, or not UTF-8)."""
    try:
        data = path.read_bytes()
    except OSError:  # listed by git but gone from the work tree
        return None
    if b"\0" in data[:8192]:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def hits(text: str, phrases: tuple[str, ...] = FORBIDDEN) -> list[tuple[int, str]]:
    """(line number, phrase) for each line of `text` that holds a phrase, case-insensitively."""
    lowered = [p.lower() for p in phrases]
    return [
        (number, phrase)
        for number, line in enumerate(text.splitlines(), start=1)
        for phrase, low in zip(phrases, lowered, strict=True)
        if low in line.lower()
    ]


def test_no_reference_to_outside_files_or_narrated_history() -> None:
    found = []
    for name in repository_files(ROOT):
        if name in EXEMPT:
            continue
        text = text_of(ROOT / name)
        if text is not None:
            found += [f"{name}:{line}: {phrase!r}" for line, phrase in hits(text)]
    assert not found, "history or an outside file named in:\n" + "\n".join(found)


def test_the_walk_sees_this_repository() -> None:
    names = repository_files(ROOT)
    assert "README.md" in names and SELF in names
    assert not any(name.startswith(".git/") for name in names)
    assert sorted(_walk(ROOT)) and "README.md" in _walk(ROOT)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (f"see {OUTSIDE_DOC} §4\n", [(1, OUTSIDE_DOC)]),
        ("ok\nAt the start of session 2 it was slow\n", [(2, "at the start of")]),
        ("fixed lift (as it always was)\n", [(1, "as it always was")]),
        ("what the executor does\n", []),
    ],
)
def test_hits_finds_each_phrase_on_its_line(text: str, expected: list[tuple[int, str]]) -> None:
    assert hits(text) == expected


def test_binary_files_are_skipped(tmp_path: Path) -> None:
    binary = tmp_path / "image.png"
    binary.write_bytes(b"\x89PNG\0\0" + OUTSIDE_DOC.encode())
    assert text_of(binary) is None
    latin = tmp_path / "latin.txt"
    latin.write_bytes(f"caf\xe9 {OUTSIDE_DOC}".encode("latin-1"))
    assert text_of(latin) is None


def test_the_readme_is_short_and_reads_from_quickstart_to_reference() -> None:
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 200, f"README.md has {len(lines)} lines; results and detail go to docs/"
    headings = [line[3:] for line in lines if line.startswith("## ")]
    order = ["Quickstart", "Concepts", "Commands", "Documentation"]
    assert [h for h in headings if h in order] == order, headings
