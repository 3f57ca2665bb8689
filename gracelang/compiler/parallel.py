"""Run a hierarchy's criteria side by side, on the caller's thread and one helper thread.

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


def criteria_in_parallel(
    calls: Sequence[Callable[[], torch.Tensor]], costs: Sequence[float] | None = None
) -> list[torch.Tensor]:
    """The results of `calls`, in order; an exception of any call is raised here.

    Without `costs` the first call runs here and the rest on the helper; with them (seconds,
    estimated per call) the calls are split into the two lanes by `split_lanes`.
    """
    if len(calls) < 2 or threading.current_thread().name.startswith(_PREFIX):
        return [call() for call in calls]
    here, helper = split_lanes(costs) if costs is not None else ([0], list(range(1, len(calls))))
    grad = torch.is_grad_enabled()

    def lane() -> list[torch.Tensor]:
        with torch.set_grad_enabled(grad):
            return [calls[i]() for i in helper]

    future = _POOL.submit(lane)
    try:
        mine = [calls[i]() for i in here]
    finally:
        theirs = future.result()  # waits even if this lane raised
    out: list[torch.Tensor] = [torch.empty(0)] * len(calls)
    for i, result in zip([*here, *helper], [*mine, *theirs], strict=True):
        out[i] = result
    return out


def split_lanes(costs: Sequence[float]) -> tuple[list[int], list[int]]:
    """Indices of the calls for (this thread, the helper), each lane in the given order: the
    costliest first, each onto the lane with less work so far, so the lanes end together."""
    loads, lanes = [0.0, 0.0], ([], [])  # type: tuple[list[float], tuple[list[int], list[int]]]
    for i in sorted(range(len(costs)), key=lambda i: -costs[i]):
        k = 0 if loads[0] <= loads[1] else 1
        lanes[k].append(i)
        loads[k] += costs[i]
    return sorted(lanes[0]), sorted(lanes[1])
