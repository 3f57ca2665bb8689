"""Between the AST's spans and LSP positions.

The parser counts lines by `\\n` and columns in code points, 1-based, the end exclusive. LSP
counts lines by `\\n`, `\\r\\n` or `\\r` and characters in the negotiated encoding (UTF-16 unless
the client asked for UTF-8 or UTF-32), 0-based. `LineIndex` converts both ways through offsets
into the text, so a tab, an `é` or a lone `\\r` puts nothing off by one.
"""

from __future__ import annotations

import bisect
import re

from lsprotocol import types

from gracelang.lang import ast

_LSP_BREAK = re.compile(r"\r\n|\r|\n")


def _units(text: str, encoding: str) -> int:
    """The length of `text` in the position encoding's code units."""
    if encoding == types.PositionEncodingKind.Utf8:
        return len(text.encode("utf-8", errors="surrogatepass"))
    if encoding == types.PositionEncodingKind.Utf32:
        return len(text)
    return len(text.encode("utf-16-le", errors="surrogatepass")) // 2


class LineIndex:
    """Line starts of one text, for the parser's lines and for the client's."""

    def __init__(self, text: str, encoding: str = types.PositionEncodingKind.Utf16) -> None:
        self.text = text
        self.encoding = encoding
        self._span_lines = [0] + [m.end() for m in re.finditer("\n", text)]
        self._lsp_lines = [0] + [m.end() for m in _LSP_BREAK.finditer(text)]

    def span_offset(self, line: int, column: int) -> int:
        """The offset of a 1-based (line, column) as the parser reports it, clamped to the text."""
        row = min(max(line, 1), len(self._span_lines)) - 1
        start = self._span_lines[row]
        end = self._span_lines[row + 1] - 1 if row + 1 < len(self._span_lines) else len(self.text)
        return min(start + max(column - 1, 0), max(end, start))

    def span_of_offset(self, offset: int) -> tuple[int, int]:
        """The parser's 1-based (line, column) of an offset."""
        row = bisect.bisect_right(self._span_lines, offset) - 1
        return row + 1, offset - self._span_lines[row] + 1

    def position(self, offset: int) -> types.Position:
        offset = min(max(offset, 0), len(self.text))
        row = bisect.bisect_right(self._lsp_lines, offset) - 1
        start = self._lsp_lines[row]
        return types.Position(row, _units(self.text[start:offset], self.encoding))

    def offset(self, position: types.Position) -> int:
        """The offset of an LSP position; past the end of its line means the line's end."""
        if position.line >= len(self._lsp_lines):
            return len(self.text)
        start = self._lsp_lines[position.line]
        end = len(self.text)
        if position.line + 1 < len(self._lsp_lines):
            end = self._lsp_lines[position.line + 1]
        line = _LSP_BREAK.sub("", self.text[start:end])
        units = 0
        for i, char in enumerate(line):
            if units >= position.character:
                return start + i
            units += _units(char, self.encoding)
        return start + len(line)

    def offsets(self, span: ast.Span) -> tuple[int, int]:
        """The [begin, end) offsets of a span."""
        begin = self.span_offset(span.line, span.column)
        return begin, max(self.span_offset(span.end_line, span.end_column), begin)

    def range(self, span: ast.Span) -> types.Range:
        return self.offset_range(*self.offsets(span))

    def offset_range(self, begin: int, end: int) -> types.Range:
        return types.Range(self.position(begin), self.position(end))

    def whole(self) -> types.Range:
        return types.Range(self.position(0), self.position(len(self.text)))

    def contains(self, span: ast.Span, offset: int) -> bool:
        """Whether `offset` lies in `span` or just after it (the cursor at a word's end)."""
        begin, end = self.offsets(span)
        return begin <= offset <= end
