"""Formatting: the whole document in the layout of `gracec fmt` (`gracelang.lang.formatter`).

A document that does not parse is left as it is (no edits): its diagnostics say why. The server
offers formatting only where the formatter is installed.
"""

from __future__ import annotations

import importlib.util

from lsprotocol import types

from gracelang.errors import GraceSyntaxError
from gracelang.lsp.documents import Documents

FORMATTER = "gracelang.lang.formatter"


def formatter_available() -> bool:
    return importlib.util.find_spec(FORMATTER) is not None


def formatting(documents: Documents, uri: str) -> list[types.TextEdit] | None:
    current = documents.get(uri)
    if current is None:
        return None
    from gracelang.lang.formatter import format_source  # the formatter of `gracec fmt`

    try:
        formatted = format_source(current.text, current.path)
    except GraceSyntaxError:
        return []
    if formatted == current.text:
        return []
    return [types.TextEdit(current.index.whole(), formatted)]
