"""One torch thread for the hot paths.

gracelang's criteria run many small tensor operations. On a 2-core machine one intra-op thread
measured 3 to 40 times faster than two on such ops (waking the second thread costs more than the
op, far more when other processes hold the cores; bench_compile, bench_criteria, bench_stability).
Torch's thread count is process-wide, so it is set only inside the block and then restored.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import torch


@contextmanager
def single_thread() -> Iterator[None]:
    """Set torch to one intra-op thread inside the block, restoring the caller's setting after."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)
