"""Import PyBullet without its 'pybullet build time' banner (it would pollute CLI output).

The C extension prints the banner straight to the process's file descriptors, so they are
pointed at /dev/null for the duration of the import (and C's stdio buffers flushed there).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator


def _flush_c_stdio() -> None:
    with contextlib.suppress(Exception):
        import ctypes

        ctypes.CDLL(None).fflush(None)


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Discard what C code prints to file descriptors 1 and 2 inside the block."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    try:
        saved = {fd: os.dup(fd) for fd in (1, 2)}
    except OSError:  # no such descriptors: nothing to protect
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        for fd in saved:
            os.dup2(devnull, fd)
        yield
        _flush_c_stdio()
    finally:
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


def import_pybullet_quietly() -> None:
    """Import pybullet once with its banner discarded (no effect if already imported)."""
    if "pybullet" in sys.modules:
        return
    with quiet_stdout():
        import pybullet  # noqa: F401


import_pybullet_quietly()  # on import of this module, before any sibling imports pybullet
