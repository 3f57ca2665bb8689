"""The one entry to the intent readers: the lexicon parser (default) or the embedding matcher."""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from gracelang.intent.intent import Intent
from gracelang.intent.parser import read_parsed

if TYPE_CHECKING:
    from gracelang.intent.embedding import EmbeddingIntentReader

METHODS = ("parser", "embedding")


def read_intent(sentence: str, method: str = "parser") -> Intent:
    """Read the task, the object named and a confidence from a sentence.

    Args:
        sentence: what the user said, e.g. "hand over the scissors".
        method: "parser" (default, the lexicon patterns, `parser.py`) or "embedding" (the
            optional learned matcher; needs `pip install gracelang[intent-embed]`).
    """
    if method == "embedding":
        return _embedding_reader().read(sentence)
    if method != "parser":
        raise ValueError(f"unknown intent method {method!r}; valid: {', '.join(METHODS)}")
    return read_parsed(sentence)


@cache
def _embedding_reader() -> EmbeddingIntentReader:
    from gracelang.intent.embedding import EmbeddingIntentReader

    return EmbeddingIntentReader()
