"""`stability.net`: a learned point-cloud stability classifier with shipped weights."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("stability.net")
class NetStability(NotAvailableYet):
    """Learned stability: a PointNet-style network over object points in the grasp frame."""

    issue = "issue #6 (stability criteria)"
    params = (
        Param("points", "integer", 512, "object points sampled per grasp", 16, 8192),
        Param("temperature", "number", 1.0, "divides the logit", 0.0, None, low_open=True),
        Param("seed", "integer", 0, "seed of the deterministic point sampling", 0, None),
    )
