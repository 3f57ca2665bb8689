"""A run folder written under a staging name and renamed into place when complete.

A reader (a person, a robot stack polling `runs/`, `gracec view`) never sees half a run: every
file of a run is written into `.NAME.partial` beside the final folder, and the rename at the end
publishes all of them at once. A run that fails leaves nothing behind.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

RUNS = Path("runs")  # where runs go when no folder is given


def new_run_folder(rules: Path, source: str | Path) -> Path:
    """`runs/STAMP-RULES-SOURCE` (with -2, -3, ... if taken); not created."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = RUNS / f"{stamp}-{rules.stem}-{Path(source).stem}"
    folder, k = base, 1
    while folder.exists() or _staging(folder).exists():
        k += 1
        folder = base.with_name(f"{base.name}-{k}")
    return folder


def _staging(final: Path) -> Path:
    return final.with_name(f".{final.name}.partial")


class RunFolder:
    """Files go to `staged / NAME`; `final / NAME` is where they will be once published.

    `publish()` renames the staged folder to the final one (replacing a folder the user named
    with `--out`); `discard()` removes it. Used as a context manager, an exception discards.
    """

    def __init__(self, final: Path) -> None:
        self.final = final
        self.staged = _staging(final)
        shutil.rmtree(self.staged, ignore_errors=True)
        self.staged.mkdir(parents=True)

    @classmethod
    def create(cls, out: Path | None, rules: Path, source: str | Path) -> RunFolder:
        """The folder `out`, else a new `runs/STAMP-RULES-SOURCE`."""
        return cls(out if out is not None else new_run_folder(rules, source))

    def path(self, name: str) -> Path:
        """Where to write NAME now (inside the staged folder; subfolders are made)."""
        path = self.staged / name
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    def published(self, path: Path) -> str:
        """A staged file's path once published, for the report's list of files."""
        return str(self.final / path.relative_to(self.staged))

    def publish(self) -> Path:
        if self.final.exists():
            shutil.rmtree(self.final)
        self.staged.rename(self.final)
        return self.final

    def discard(self) -> None:
        shutil.rmtree(self.staged, ignore_errors=True)

    def __enter__(self) -> RunFolder:
        return self

    def __exit__(self, exc_type: object, exc: BaseException | None, tb: object) -> None:
        if exc is not None:
            self.discard()
