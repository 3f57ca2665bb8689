"""`execution.reach`: IK for the grasp and the pre-grasp, and manipulability there."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("execution.reach")
class ReachCriterion(NotAvailableYet):
    """Reachability: p = σ(-C d) if IK fails (d ≥ ik_tolerance), else σ(C (ω - ω_min))."""

    issue = "issue #3 (execution and collision criteria)"
    params = (
        Param("omega_min", "number", 0.001, "manipulability threshold ω_th", 0.0, None),
        Param(
            "ik_tolerance",
            "length",
            0.01,
            "SE(3) distance under which IK succeeded",
            0.0,
            None,
            low_open=True,
        ),
        Param(
            "pregrasp", "length", 0.05, "pre-grasp offset back along the approach axis", 0.0, 0.5
        ),
        Param(
            "sharpness", "number", 1000.0, "slope C_m = C_w of the logits", 0.0, None, low_open=True
        ),
        Param("solver", "string", "dls", "IK solver", choices=("dls", "ipopt")),
    )
