"""The robot descriptions shipped with gracelang (`gracelang/robots/shipped/NAME.toml`)."""

from __future__ import annotations

from pathlib import Path

FOLDER = Path(__file__).resolve().parent / "shipped"
SUFFIX = ".toml"


def names() -> list[str]:
    """The shipped descriptions' names, sorted."""
    return sorted(p.stem for p in FOLDER.glob("*" + SUFFIX) if p.is_file())


def path_of(name: str) -> Path:
    """The file of the shipped description `name`; KeyError if there is none. One file check,
    not a listing: criteria resolve their context's robot at every evaluation."""
    path = FOLDER / (name + SUFFIX)
    if not name or Path(name).name != name or not path.is_file():
        raise KeyError(name)
    return path
