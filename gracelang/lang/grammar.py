"""Finds `grace.lark`: inside the installed package, or at the top of a source checkout."""

from __future__ import annotations

from functools import cache
from importlib import resources
from pathlib import Path

_CHECKOUT_GRAMMAR = Path(__file__).resolve().parents[2] / "grammar" / "grace.lark"


@cache
def grammar_text() -> str:
    """The grammar text. A wheel ships it as `gracelang/grammar/grace.lark`."""
    packaged = resources.files("gracelang") / "grammar" / "grace.lark"
    if packaged.is_file():
        return packaged.read_text(encoding="utf-8")
    if _CHECKOUT_GRAMMAR.is_file():
        return _CHECKOUT_GRAMMAR.read_text(encoding="utf-8")
    raise FileNotFoundError(
        f"grace.lark not found in the package nor at {_CHECKOUT_GRAMMAR}; reinstall gracelang"
    )
