"""The user cache folder for what gracelang derives from a robot description on first use.

`$GRACELANG_CACHE`, else `$XDG_CACHE_HOME/gracelang` (`~/.cache/gracelang` without it). What is
kept there is named by a content hash (gracelang.robots.file_hash), so a stale entry is never
read, and written atomically (`write_atomic`), so processes may fill it at once.
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_root() -> Path:
    """The cache folder (not created)."""
    root = os.environ.get("GRACELANG_CACHE")
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "gracelang"


def write_atomic(path: Path, data: bytes) -> None:
    """`data` at `path`, whole or not at all (a temporary file beside it, then a rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    partial.write_bytes(data)
    partial.replace(path)
