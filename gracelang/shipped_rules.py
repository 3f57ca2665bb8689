"""The rules files shipped with gracelang, and rules arguments that name one of them.

A wheel ships the checkout's `rules/` folder as `gracelang/rules/`; a source checkout (or an
editable install) reads `rules/` at its top. A rules argument is a path when that file exists, else
the name of a shipped file (`handover` or `handover.grace`), so `gracec handover --scene shelf` runs
anywhere gracelang is installed.
"""

from __future__ import annotations

import difflib
from pathlib import Path

from gracelang.errors import ParameterError

SUFFIX = ".grace"
_PACKAGED = Path(__file__).resolve().parent / "rules"
_CHECKOUT = Path(__file__).resolve().parents[1] / "rules"


def folder() -> Path:
    """The folder of the shipped rules: the package's own in a wheel, else the checkout's."""
    if _PACKAGED.is_dir():
        return _PACKAGED
    if _CHECKOUT.is_dir():
        return _CHECKOUT
    raise FileNotFoundError(
        f"the shipped rules are neither in the package ({_PACKAGED}) nor at {_CHECKOUT}; "
        "reinstall gracelang"
    )


def names() -> list[str]:
    """The shipped rules files' names without `.grace`, sorted."""
    return sorted(p.stem for p in folder().glob("*" + SUFFIX) if p.is_file())


def files() -> list[Path]:
    """Every shipped file, subfolders' included, relative to `folder()`, sorted."""
    root = folder()
    found = (p for p in root.rglob("*") if p.is_file() and "__pycache__" not in p.parts)
    return sorted(p.relative_to(root) for p in found)


def path_of(name: str) -> Path:
    """The shipped file called `name` (with or without `.grace`); KeyError if there is none."""
    stem = name.removesuffix(SUFFIX)
    if stem not in names():
        raise KeyError(name)
    return folder() / (stem + SUFFIX)


def find(argument: str) -> Path | None:
    """An existing file as given; else the shipped file the argument names; else None."""
    given = Path(argument)
    if given.is_file():
        return given
    try:
        return path_of(argument)
    except KeyError:
        return None


def suggestion(argument: str) -> str:
    """'did you mean ...' (when a shipped name is close) and the shipped names, for a message."""
    shipped = names()
    close = difflib.get_close_matches(Path(argument).name.removesuffix(SUFFIX), shipped, n=1)
    mean = f"did you mean '{close[0]}'? " if close else ""
    return f"{mean}shipped rules: {', '.join(shipped)} (`gracec rules` describes them)"


def resolve(argument: str) -> str:
    """The rules file `argument` stands for (see `find`); ParameterError names the shipped ones."""
    found = find(argument)
    if found is None:
        raise ParameterError(
            "rules",
            "gracec",
            f"no rules file '{argument}': no such file here, and no shipped rules of that name",
            suggestion(argument),
        )
    return str(found)
