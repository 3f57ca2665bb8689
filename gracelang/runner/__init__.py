"""The jobs behind the commands (run, sensor run, rank, compare, scene, bench trials): short
compositions of one pipeline of stages (pipeline.py, stages.py); the only stage that joins sim
and optim.

Exports are imported on first use (`gracelang.lazy`), so that a trial worker that only needs
`runner.executing` does not load the optimizer and torch.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    "CompareRequest": "gracelang.runner.compare_job",
    "Display": "gracelang.runner.display",
    "NoGrasp": "gracelang.runner.pipeline",
    "Perceived": "gracelang.runner.pipeline",
    "RankOutcome": "gracelang.runner.rank_job",
    "RankRequest": "gracelang.runner.rank_job",
    "RunOutcome": "gracelang.runner.job",
    "RunRequest": "gracelang.runner.request",
    "SensorRequest": "gracelang.runner.sensor_job",
    "run_compare": "gracelang.runner.compare_job",
    "run_job": "gracelang.runner.job",
    "run_rank": "gracelang.runner.rank_job",
    "run_sensor_job": "gracelang.runner.sensor_job",
}
__getattr__ = lazy_exports(__name__, _SOURCES, globals())
if TYPE_CHECKING:
    from gracelang.runner.compare_job import CompareRequest, run_compare
    from gracelang.runner.display import Display
    from gracelang.runner.job import RunOutcome, run_job
    from gracelang.runner.pipeline import NoGrasp, Perceived
    from gracelang.runner.rank_job import RankOutcome, RankRequest, run_rank
    from gracelang.runner.request import RunRequest
    from gracelang.runner.sensor_job import SensorRequest, run_sensor_job

__all__ = [
    "CompareRequest",
    "Display",
    "NoGrasp",
    "Perceived",
    "RankOutcome",
    "RankRequest",
    "RunOutcome",
    "RunRequest",
    "SensorRequest",
    "run_compare",
    "run_job",
    "run_rank",
    "run_sensor_job",
]
