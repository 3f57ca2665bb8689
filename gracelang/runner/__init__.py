"""The main job behind `gracec RULES --scene NAME`: the only stage that joins sim and optim.

Exports are imported on first use (`gracelang.lazy`), so that a trial worker that only needs
`runner.executing` does not load the optimizer and torch.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    "Display": "gracelang.runner.display",
    "ExecutedGrasp": "gracelang.runner.report",
    "RunOutcome": "gracelang.runner.job",
    "RunReport": "gracelang.runner.report",
    "RunRequest": "gracelang.runner.request",
    "run_job": "gracelang.runner.job",
    "summary_table": "gracelang.runner.summary",
}
__getattr__ = lazy_exports(__name__, _SOURCES, globals())
if TYPE_CHECKING:
    from gracelang.runner.display import Display
    from gracelang.runner.job import RunOutcome, run_job
    from gracelang.runner.report import ExecutedGrasp, RunReport
    from gracelang.runner.request import RunRequest
    from gracelang.runner.summary import summary_table

__all__ = [
    "Display",
    "ExecutedGrasp",
    "RunOutcome",
    "RunReport",
    "RunRequest",
    "run_job",
    "summary_table",
]
