"""The jobs behind `gracec RULES --scene NAME` and `gracec rank`: the only stage that joins sim
and optim.

Exports are imported on first use (`gracelang.lazy`), so that a trial worker that only needs
`runner.executing` does not load the optimizer and torch.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    "Display": "gracelang.runner.display",
    "ExecutedGrasp": "gracelang.runner.report",
    "RankOutcome": "gracelang.runner.rank",
    "RankRequest": "gracelang.runner.rank",
    "Ranking": "gracelang.runner.ranking",
    "RunOutcome": "gracelang.runner.job",
    "RunReport": "gracelang.runner.report",
    "RunRequest": "gracelang.runner.request",
    "rank_grasps": "gracelang.runner.ranking",
    "ranked_table": "gracelang.runner.ranking",
    "run_job": "gracelang.runner.job",
    "run_rank": "gracelang.runner.rank",
    "summary_table": "gracelang.runner.summary",
}
__getattr__ = lazy_exports(__name__, _SOURCES, globals())
if TYPE_CHECKING:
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
