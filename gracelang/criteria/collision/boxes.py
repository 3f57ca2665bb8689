"""`collision.boxes`: signed distance from the environment cloud to the gripper boxes."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("collision.boxes")
class BoxesCollision(NotAvailableYet):
    """Clearance: p = σ(C_c (d_min - clearance)), d_min over points and gripper boxes."""

    issue = "issue #3 (execution and collision criteria)"
    params = (
        Param("clearance", "length", 0.0025, "required distance d_th", 0.0, 0.1),
        Param("sharpness", "number", 1000.0, "slope C_c of the logit", 0.0, None, low_open=True),
    )
