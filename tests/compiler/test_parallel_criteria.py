"""`criteria_in_parallel`: order, grad mode, errors, and no deadlock when nested."""

from __future__ import annotations

import threading

import pytest
import torch

from gracelang.compiler.parallel import criteria_in_parallel


def test_results_come_back_in_order_with_the_callers_grad_mode() -> None:
    x = torch.ones(3, requires_grad=True)
    calls = [lambda k=k: x * k for k in range(4)]
    out = criteria_in_parallel(calls)
    assert [float(o[0].detach()) for o in out] == [0.0, 1.0, 2.0, 3.0]
    assert all(o.requires_grad for o in out)
    with torch.no_grad():
        assert not any(o.requires_grad for o in criteria_in_parallel(calls))


def test_the_others_run_on_another_thread_and_their_errors_reach_the_caller() -> None:
    threads = []

    def record() -> torch.Tensor:
        threads.append(threading.current_thread().name)
        return torch.zeros(1)

    criteria_in_parallel([record, record])
    assert threads[0] != threads[1]

    def fail() -> torch.Tensor:
        raise ValueError("backend broke")

    with pytest.raises(ValueError, match="backend broke"):
        criteria_in_parallel([record, fail])


def test_a_call_from_the_helper_thread_runs_inline() -> None:
    """A criterion that itself evaluates a hierarchy must not wait on its own thread."""

    def nested() -> torch.Tensor:
        return torch.stack(criteria_in_parallel([lambda: torch.ones(()), lambda: torch.ones(())]))

    out = criteria_in_parallel([lambda: torch.zeros(2), nested])
    assert torch.equal(out[1], torch.ones(2))


def test_lanes_balance_the_measured_costs_and_results_keep_their_order() -> None:
    from gracelang.compiler.parallel import split_lanes

    here, helper = split_lanes([0.4, 0.3, 0.2, 0.2])  # as clear, stable, region, reach
    assert sorted(here + helper) == [0, 1, 2, 3]
    loads = [sum([0.4, 0.3, 0.2, 0.2][i] for i in lane) for lane in (here, helper)]
    assert max(loads) == pytest.approx(0.6)  # not 0.7 (first call alone vs the rest)
    calls = [lambda k=k: torch.full((2,), float(k)) for k in range(4)]
    out = criteria_in_parallel(calls, [0.4, 0.3, 0.2, 0.2])
    assert [float(o[0]) for o in out] == [0.0, 1.0, 2.0, 3.0]


@pytest.mark.slow
def test_gradient_steps_give_the_same_grasps_whatever_ran_before() -> None:
    """Criteria that share an autograd graph (the arm's IK solution of execution.reach and
    collision.robot) differentiate on one thread: autograd orders a backward pass by per-thread
    creation counters, so graphs built on two threads summed their gradients in an order that
    depended on what those threads had run before (answers differing by 1e-16 .. 1e-14)."""
    from pathlib import Path

    from gracelang.service import GraspService

    service = GraspService(Path(__file__).parents[2] / "rules")

    def grasps(seed: int) -> list:
        request = {"rules": "handover.grace", "context": {"scene": "shelf"}, "seed": seed}
        return service.answer(request)["grasps"]

    first = [grasps(seed) for seed in (0, 1)]
    assert [grasps(seed) for seed in (0, 1)] == first
