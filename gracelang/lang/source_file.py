"""Reading a source file safely: only regular files, and at most `MAX_SOURCE_BYTES` of them.

`use "/dev/zero"` or `gracec check /dev/zero` must end in a diagnostic, not in a read without
end (a MemoryError, or the process killed for memory), and a named pipe must not block the
checker. So the file is stat-ed before it is opened (a device or a pipe is never opened), opened
without blocking, checked again on the open descriptor (it may have been swapped in between),
and read up to one byte past the limit.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from gracelang.errors import GraceError

MAX_SOURCE_BYTES = 1 << 20  # 1 MiB: rule files are a few kB; anything larger is a mistake
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISSOCK, "a socket"),
)


class Refused(GraceError):
    """The path exists but is not something to read as source: a diagnostic's code and text
    (the loader turns it into that diagnostic; it never reaches a user as an exception)."""

    def __init__(self, code: str, message: str, hint: str) -> None:
        super().__init__(message)
        self.code, self.message, self.hint = code, message, hint


def read_bounded(path: Path, shown: str) -> bytes:
    """The bytes of the regular file at `path` (symlinks followed), shown as `shown`.

    Raises `Refused` for anything but a regular file of at most `MAX_SOURCE_BYTES`, and
    `OSError` (e.g. `FileNotFoundError`) when the file cannot be had at all.
    """
    _check(os.stat(path), shown)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    with os.fdopen(os.open(path, flags), "rb") as f:
        _check(os.fstat(f.fileno()), shown)
        data = f.read(MAX_SOURCE_BYTES + 1)
    if len(data) > MAX_SOURCE_BYTES:
        raise _too_large(shown, None)
    return data


def _check(status: os.stat_result, shown: str) -> None:
    if not stat.S_ISREG(status.st_mode):
        kind = next((name for test, name in _KINDS if test(status.st_mode)), "not a regular file")
        hint = "only regular files are read as source; give the path of a .grace file"
        if stat.S_ISDIR(status.st_mode):
            hint += f" in it, e.g. '{os.path.join(shown, 'common.grace')}'"
        raise Refused("not-a-file", f"'{shown}' is {kind}, not a file", hint)
    if status.st_size > MAX_SOURCE_BYTES:
        raise _too_large(shown, status.st_size)


def _too_large(shown: str, size: int | None) -> Refused:
    told = f" ({size} bytes)" if size is not None else ""
    return Refused(
        "file-too-large",
        f"'{shown}' is larger than 1 MiB{told}",
        f"a .grace file may have at most {MAX_SOURCE_BYTES} bytes; rule files are a few kB",
    )
