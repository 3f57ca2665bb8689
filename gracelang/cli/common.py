"""What several commands share: printing diagnostics, the torch thread setting."""

from __future__ import annotations

import os
from typing import TextIO

from gracelang.compiler.frontend import Analysis
from gracelang.lang.diagnostics import render_all


def report_diagnostics(analysis: Analysis, err: TextIO) -> None:
    """Every diagnostic of `analysis`, rendered with its source line and caret, on `err`."""
    if analysis.diagnostics:
        print(render_all(analysis.diagnostics, analysis.sources), file=err)


def one_torch_thread() -> None:
    """The criteria run many small tensor operations: on a shared 2-core machine one torch
    thread is 3-4x faster than two (benchmarks/bench_criteria.py --threads). GRACE_THREADS
    overrides."""
    import torch

    torch.set_num_threads(int(os.environ.get("GRACE_THREADS", "1")))
