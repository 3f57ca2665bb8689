"""Progress on stderr for the long stages of a run: live bars on a terminal, lines otherwise."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO


class Display:
    """Stage lines with their wall time; per-iteration and per-trial updates."""

    def __init__(self, stream: TextIO | None = None, quiet: bool = False) -> None:
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.live = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.timings: dict[str, float] = {}

    def _write(self, text: str, transient: bool = False) -> None:
        if self.quiet:
            return
        if self.live and transient:
            self.stream.write("\r\x1b[2K" + text)
        else:
            self.stream.write(("\r\x1b[2K" if self.live else "") + text + "\n")
        self.stream.flush()

    @contextmanager
    def stage(self, name: str, label: str) -> Iterator[None]:
        """Times a stage into `timings[name]` and prints `label ... 1.23 s`."""
        self._write(f"{label} ...", transient=True)
        start = time.perf_counter()
        try:
            yield
        finally:
            self.timings[name] = time.perf_counter() - start
            self._write(f"{label} ... {self.timings[name]:.2f} s")

    def iteration(self, t: int, total: int, best_utility: float) -> None:
        self._write(f"  iteration {t}/{total}: best U = {best_utility:.4f}", transient=t < total)

    def trial(self, i: int, total: int, category: str) -> None:
        self._write(f"  grasp {i}/{total}: {category}", transient=i < total)

    def note(self, text: str) -> None:
        self._write(text)
