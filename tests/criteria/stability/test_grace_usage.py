"""Both stability criteria from a .grace file: parameters with units, evaluation, gradients."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from stability_testkit import box_context, good_grasp, poor_grasps, tensor

import gracelang
from gracelang.errors import GraceError

SOURCE = """
hierarchy stable_first
criterion net  = stability.net(points = 256, temperature = 2, seed = 1)
criterion anti = stability.antipodal(friction = 0.6, opening = 7 cm, softness = 1.5 mm)
priority 1: net
priority 2: anti
"""


def test_compiles_evaluates_and_ranks_a_good_grasp_first():
    h = gracelang.compile_source(SOURCE)
    T = tensor(np.concatenate([good_grasp()[None], poor_grasps()]))
    ev = h.evaluate(T, box_context())
    utility = ev.utility.detach().numpy()
    assert utility.argmax() == 0
    assert set(ev.probabilities) == {"net", "anti"}


def test_lower_bound_has_gradients():
    h = gracelang.compile_source(SOURCE)
    T = tensor(good_grasp()).requires_grad_(True)
    (g,) = torch.autograd.grad(h.lower_bound(T, box_context()).sum(), T)
    assert torch.isfinite(g).all() and g.abs().max() > 0


def test_schema_rejects_a_length_in_degrees():
    with pytest.raises(GraceError):
        gracelang.compile_source(
            "criterion a = stability.antipodal(opening = 7 deg)\npriority 1: a\n"
        )
