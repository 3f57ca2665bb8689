"""`require_grasps`: what a criterion accepts; a batch changed in place is checked again."""

from __future__ import annotations

import pytest
import torch

from gracelang.errors import BackendError
from gracelang.geometry.validate import require_grasps


def test_rigid_batches_pass_and_others_name_the_first_bad_row() -> None:
    T = torch.eye(4, dtype=torch.float64).repeat(3, 1, 1)
    require_grasps(T, "test")
    bad = T.clone()
    bad[1, :3, :3] *= 2.0
    with pytest.raises(BackendError, match=r"1 of 3 grasps .* index 1"):
        require_grasps(bad, "test")
    with pytest.raises(BackendError, match="float64"):
        require_grasps(T.float(), "test")


def test_a_batch_modified_after_it_passed_is_checked_again() -> None:
    """The check is skipped only for the very batch that passed, unmodified since."""
    T = torch.eye(4, dtype=torch.float64).repeat(2, 1, 1)
    require_grasps(T, "test")
    require_grasps(T, "test")
    T[0, 0, 3] = float("nan")
    with pytest.raises(BackendError, match="not rigid"):
        require_grasps(T, "test")
