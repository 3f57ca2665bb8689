"""one_thread: same values and first derivatives as a direct call, thread setting restored."""

from __future__ import annotations

import torch

from gracelang.criteria.stability.threads import one_thread, single_thread


def f(x: torch.Tensor) -> torch.Tensor:
    return (x.sin() * x.sum(-1, keepdim=True)).sum(-1)


def test_values_and_gradients_match_a_direct_call():
    x = torch.randn(5, 3, dtype=torch.float64, requires_grad=True)
    (direct,) = torch.autograd.grad(f(x).sum(), x)
    y = one_thread(f, x)
    (wrapped,) = torch.autograd.grad(y.sum(), x)
    torch.testing.assert_close(y, f(x))
    torch.testing.assert_close(wrapped, direct)


def test_thread_setting_is_restored_even_on_error():
    before = torch.get_num_threads()
    try:
        with single_thread():
            assert torch.get_num_threads() == 1
            raise ValueError
    except ValueError:
        pass
    assert torch.get_num_threads() == before
    one_thread(f, torch.randn(2, 3))
    assert torch.get_num_threads() == before
