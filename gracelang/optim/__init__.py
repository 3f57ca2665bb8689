"""optim stage: GRaCE-OPT and the baselines (filter, es, gradient) behind `optimize`."""

from gracelang.optim.methods import METHODS, Method, get_method
from gracelang.optim.optimize import drawn_count, optimize, resolve_params
from gracelang.optim.result import IterationStats, OptimizationResult

__all__ = [
    "METHODS",
    "IterationStats",
    "Method",
    "OptimizationResult",
    "drawn_count",
    "get_method",
    "optimize",
    "resolve_params",
]
