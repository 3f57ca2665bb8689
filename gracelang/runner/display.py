"""Progress on stderr for the long stages of a run: live bars on a terminal, lines otherwise.

One mechanism for every long loop (perception's cameras, the optimizer's iterations, the
executed grasps, a bench sweep's trials): `Display.progress` draws `label [####----] 3/8
12 s left` redrawn in place on a terminal, and writes a plain line at each tenth of the way
(and at the end) where stderr is a file or a pipe, so logs stay short.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

BAR_WIDTH = 24  # characters


def progress_text(label: str, done: int, total: int, elapsed: float, note: str = "") -> str:
    """`label [####----] done/total, ~ETA left[: note]`, the ETA from the mean time per step."""
    filled = BAR_WIDTH * done // max(total, 1)
    bar = "#" * filled + "-" * (BAR_WIDTH - filled)
    if done >= total:
        when = f"{elapsed:.1f} s"
    elif done > 0:
        when = f"~{elapsed / done * (total - done):.0f} s left"
    else:
        when = "…"
    return f"{label} [{bar}] {done}/{total}, {when}" + (f": {note}" if note else "")


class Display:
    """Stage lines with their wall time; progress bars for the loops inside a stage."""

    def __init__(self, stream: TextIO | None = None, quiet: bool = False) -> None:
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.live = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.timings: dict[str, float] = {}
        self._started: dict[str, float] = {}  # progress label -> start [s]
        self._tenth: dict[str, int] = {}  # progress label -> last tenth written (not live)
        self._stage_start: float | None = None  # [s] of the stage running, if any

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
        start = self._stage_start = time.perf_counter()
        try:
            yield
        finally:
            self._stage_start = None
            self.timings[name] = time.perf_counter() - start
            self._write(f"{label} ... {self.timings[name]:.2f} s")

    def progress(self, label: str, done: int, total: int, note: str = "") -> None:
        """Step `done` of `total` of a loop; its clock starts with the stage it runs in, else at
        its first call (or a call with done = 0)."""
        now = time.perf_counter()
        if done <= 0 or label not in self._started:
            start = now if done <= 0 or self._stage_start is None else self._stage_start
            self._started[label], self._tenth[label] = start, -1
        text = progress_text(label, done, total, now - self._started[label], note)
        finished = done >= total
        if self.live:
            self._write(text, transient=not finished)
        elif finished or (done > 0 and 10 * done // max(total, 1) > self._tenth[label]):
            self._tenth[label] = 10 * done // max(total, 1)
            self._write(text)
        if finished:
            self._started.pop(label, None)

    def iteration(self, t: int, total: int, best_utility: float) -> None:
        self.progress("  iterations", t, total, f"best U = {best_utility:.4f}")

    def trial(self, i: int, total: int, category: str) -> None:
        self.progress("  grasps", i, total, category)

    def note(self, text: str) -> None:
        self._write(text)
