"""The jobs behind `gracec RULES --scene NAME` and `gracec rank`: the only stage that joins sim
and optim."""

from gracelang.runner.display import Display
from gracelang.runner.job import RunOutcome, run_job
from gracelang.runner.rank import RankOutcome, RankRequest, run_rank
from gracelang.runner.ranking import Ranking, rank_grasps, ranked_table
from gracelang.runner.report import ExecutedGrasp, RunReport
from gracelang.runner.request import RunRequest
from gracelang.runner.summary import summary_table

__all__ = [
    "Display",
    "ExecutedGrasp",
    "RankOutcome",
    "RankRequest",
    "Ranking",
    "RunOutcome",
    "RunReport",
    "RunRequest",
    "rank_grasps",
    "ranked_table",
    "run_job",
    "run_rank",
    "summary_table",
]
