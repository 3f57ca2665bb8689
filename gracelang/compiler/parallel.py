"""Run a hierarchy's criteria side by side: the first on the caller's thread, the rest on one
helper thread, in order.

Criteria are independent functions of the same grasps, and most of their time is spent in
torch operations or the compiled IK kernel, which release the GIL, so two of them overlap on two
cores. Torch's grad mode is per thread, so the caller's is carried over. A call made from the
helper thread itself (a criterion that evaluates a hierarchy) runs everything inline rather than
wait on its own thread.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

import torch

_PREFIX = "gracelang-criteria"
_POOL = ThreadPoolExecutor(max_workers=1, thread_name_prefix=_PREFIX)


def criteria_in_parallel(calls: Sequence[Callable[[], torch.Tensor]]) -> list[torch.Tensor]:
    """The results of `calls`, in order; an exception of any call is raised here."""
    if len(calls) < 2 or threading.current_thread().name.startswith(_PREFIX):
        return [call() for call in calls]
    grad = torch.is_grad_enabled()

    def with_grad_mode(call: Callable[[], torch.Tensor]) -> torch.Tensor:
        with torch.set_grad_enabled(grad):
            return call()

    futures = [_POOL.submit(with_grad_mode, call) for call in calls[1:]]
    try:
        first = calls[0]()
    finally:
        rest = [future.result() for future in futures]  # waits even if the first one raised
    return [first, *rest]
