"""`stability.antipodal`: an analytic antipodal-grasp classifier on the object cloud."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("stability.antipodal")
class AntipodalStability(NotAvailableYet):
    """Analytic stability: object between the fingers, opposing normals inside the friction cone."""

    issue = "issue #6 (stability criteria)"
    params = (
        Param(
            "friction", "number", 0.5, "friction coefficient of the friction-cone test", 0.0, 2.0
        ),
        Param("sharpness", "number", 10.0, "slope of the logit", 0.0, None, low_open=True),
        Param("points", "integer", 512, "object points sampled per grasp", 16, 8192),
    )
