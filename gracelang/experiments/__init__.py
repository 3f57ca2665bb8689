"""The paper's experiments as reproducible benchmarks (`gracec bench EXPERIMENT`).

    run = run_experiment("samples", seeds=3, workers=2, out="bench/samples")
    print(run.files["table"].read_text())

Experiments (`EXPERIMENTS`): samples (Fig. 4), ablation, optimizer (Fig. 11), priorities
(Table V), steps (Fig. 12); generalize (held-out generated scenes) and targets (every target of
every built-in scene), GRaCE-50 against a filter baseline (docs/experiments.md); engines,
GRaCE-50's executed grasps judged again by the floating hand in PyBullet and MuJoCo, on the
target alone (docs/engines.md). Trials run serially, in local processes (`workers`) or on Ray
(`ray="local"` or an address; `pip install 'gracelang[ray]'`); results are appended as trials
finish, so an interrupted sweep resumes where it stopped.
"""

from typing import TYPE_CHECKING

from gracelang.lazy import lazy_exports

_SOURCES = {
    **dict.fromkeys(
        ("EXPERIMENTS", "Curve", "Experiment", "Method", "TrialSpec", "get_experiment"),
        "gracelang.experiments.grid",
    ),
    "ResultStore": "gracelang.experiments.store",
    **dict.fromkeys(
        ("ExperimentRun", "ProgressPrinter", "plan", "run_experiment"),
        "gracelang.experiments.sweep",
    ),
    **dict.fromkeys(("GraspRecord", "TrialRow", "run_trial"), "gracelang.experiments.trial"),
}
__all__ = [
    "EXPERIMENTS",
    "Curve",
    "Experiment",
    "ExperimentRun",
    "GraspRecord",
    "Method",
    "ProgressPrinter",
    "ResultStore",
    "TrialRow",
    "TrialSpec",
    "get_experiment",
    "plan",
    "run_experiment",
    "run_trial",
]

if TYPE_CHECKING:
    from gracelang.experiments.grid import (
        EXPERIMENTS,
        Curve,
        Experiment,
        Method,
        TrialSpec,
        get_experiment,
    )
    from gracelang.experiments.store import ResultStore
    from gracelang.experiments.sweep import ExperimentRun, ProgressPrinter, plan, run_experiment
    from gracelang.experiments.trial import GraspRecord, TrialRow, run_trial

__getattr__ = lazy_exports(__name__, _SOURCES, globals())
