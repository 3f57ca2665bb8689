"""`collision.coal`: exact distances between the gripper and the scene geometry."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("collision.coal")
class ExactCollision(NotAvailableYet):
    """Exact clearance with coal (or python-fcl): p = σ(C (d_min - clearance))."""

    issue = "issue #3 (execution and collision criteria)"
    params = (
        Param("clearance", "length", 0.0025, "required distance", 0.0, 0.1),
        Param("sharpness", "number", 1000.0, "slope of the logit", 0.0, None, low_open=True),
        Param("engine", "string", "coal", "distance engine", choices=("coal", "fcl")),
    )
