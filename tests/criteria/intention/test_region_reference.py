"""intention.region against values and gradients saved from its first (all-pairs) version.

`fixtures/region_reference.npz` holds, for a synthetic knife and scissors and the perceived
shelf mug and diner spatula, the logits, their gradients w.r.t. the grasp matrices and the three
region distances under four settings (see `make_region_fixture.py`). Later implementations cull
far points and sum in another order; both are exact to float64 rounding except for the culled
soft-minimum terms, each below e^-KEEP of the largest. Hence the tolerances: values to 1e-6
relative (plus 1e-9 absolute for values near zero), gradients to 1e-5 relative to the largest
gradient entry of the case (gradients reach 1e3 per metre, and entries near zero have no
relative scale of their own).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from gracelang.context import Context
from gracelang.criteria.intention import RegionIntention

FIXTURE = Path(__file__).parent / "fixtures" / "region_reference.npz"
SETTINGS = {
    "handover": {"task": "handover", "radius": 0.03},
    "use": {"task": "use", "radius": 0.03},
    "hold": {"task": "hold", "radius": 0.001, "sharpness": 1000.0},
    "use_tau5mm": {"task": "use", "radius": 0.03, "smoothing": 0.005},
}
CONTEXTS = ("knife", "scissors", "shelf", "diner")


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    with np.load(FIXTURE) as data:
        return dict(data)


def context(ref: dict[str, np.ndarray], name: str) -> Context:
    return Context.from_arrays(
        ref[f"{name}/points"],
        part_labels=ref[f"{name}/labels"],
        part_names=tuple(str(n) for n in ref[f"{name}/names"]),
        object_kind=str(ref[f"{name}/kind"]),
    )


@pytest.mark.parametrize("setting", sorted(SETTINGS))
@pytest.mark.parametrize("name", CONTEXTS)
def test_reproduces_saved_values_and_gradients(
    reference: dict[str, np.ndarray], name: str, setting: str
) -> None:
    ctx = context(reference, name)
    criterion = RegionIntention(**SETTINGS[setting])
    T = torch.as_tensor(reference[f"{name}/T"]).clone().requires_grad_(True)
    logits = criterion.logits(T, ctx)
    (grad,) = torch.autograd.grad(logits.sum(), T)
    d = criterion.distances(T.detach(), ctx)
    distances = torch.stack([d.preferred, d.avoided, d.object], 1)
    key = f"{name}/{setting}"
    expected_grad = torch.as_tensor(reference[f"{key}/grad"])
    torch.testing.assert_close(
        logits.detach(), torch.as_tensor(reference[f"{key}/logits"]), rtol=1e-6, atol=1e-9
    )
    torch.testing.assert_close(
        distances, torch.as_tensor(reference[f"{key}/distances"]), rtol=1e-6, atol=1e-9
    )
    torch.testing.assert_close(
        grad, expected_grad, rtol=1e-5, atol=1e-5 * float(expected_grad.abs().max())
    )
