"""The one pipeline every job composes: a run with its staged folder, its reports and one policy.

A job (run, sensor run, rank, compare, a bench trial) is straight-line code over the stages in
`runner/stages.py` inside a `Run`. The failure policy is the Run's, the same for every job:

- a problem of the world (nothing perceived, nothing sampled, no grasp to execute) raises
  `NoGrasp`; the run records it as each report's `no_grasp` outcome, runs its closing steps
  (report.html), writes its reports and publishes the folder;
- anything else (bad input, a bug) propagates, and the staged folder is discarded, so no half
  run is ever left on disk.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from gracelang.artifacts import RunFolder, RunReport
from gracelang.context import Context
from gracelang.errors import GraceRuntimeError
from gracelang.runner.display import Display

if TYPE_CHECKING:
    from pathlib import Path

    from gracelang.optim import OptimizationResult
    from gracelang.report import SceneCloud


class NoGrasp(GraceRuntimeError):
    """The world offers no grasp to return or execute: the run's outcome, not a crash."""


@dataclass(frozen=True)
class Perceived:
    """What a job perceived: the target, the criteria's context and, for report.html, the
    labelled cloud (the target by part and the bodies around it by name)."""

    target: str
    context: Context
    cloud: SceneCloud | None = None


Timings = Callable[[str, dict[str, float]], dict[str, float]]


def all_timings(name: str, timings: dict[str, float]) -> dict[str, float]:
    return dict(timings)


class Run:
    """One job's run: its reports (file name -> report), staged folder and progress display.

    Use as a context manager: on a normal exit or a `NoGrasp`, the closing steps run
    (`at_close`), each report gets its stage timings (`timings(name, all)`) and is written,
    and the folder is published; on any other exception the folder is discarded.
    """

    def __init__(
        self,
        folder: RunFolder,
        reports: Mapping[str, RunReport],
        display: Display | None = None,
        timings: Timings = all_timings,
    ) -> None:
        self.folder = folder
        self.reports = dict(reports)
        self.display = display or Display()
        self._timings = timings
        self._closing: list[Callable[[], None]] = []
        self.perceived: Perceived | None = None  # set by the perception stages
        self.result: OptimizationResult | None = None  # the run's grasps, once optimized
        self.published: Path | None = None

    @property
    def report(self) -> RunReport:
        """The run's report (a job with one)."""
        (report,) = self.reports.values()
        return report

    def at_close(self, step: Callable[[], None]) -> None:
        """Run `step` when the run closes, whether or not it found grasps."""
        self._closing.append(step)

    def __enter__(self) -> Run:
        return self

    def __exit__(self, exc_type: object, exc: BaseException | None, tb: object) -> bool:
        if exc is not None and not isinstance(exc, NoGrasp):
            self.folder.discard()
            return False
        try:
            for report in self.reports.values():
                if exc is not None:
                    report.no_grasp_reason = str(exc)
            for step in self._closing:
                step()
            for name, report in self.reports.items():
                report.timings.update(self._timings(name, self.display.timings))
                report.write(self.folder, name)
            self.published = self.folder.publish()
        except BaseException:
            self.folder.discard()
            raise
        return True
