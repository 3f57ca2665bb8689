"""The main job behind `gracec RULES --scene NAME`: the only stage that joins sim and optim."""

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
