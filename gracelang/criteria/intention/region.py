"""`intention.region`: the grasp's contact region on the parts that suit the task."""

from __future__ import annotations

from gracelang.criteria.base import NotAvailableYet
from gracelang.criteria.registry import register
from gracelang.lang.schema import Param


@register("intention.region")
class RegionIntention(NotAvailableYet):
    """Task regions: contacts on preferred parts, none within `radius` of the object → p = 0."""

    issue = "issue #7 (intention)"
    params = (
        Param("task", "string", "auto",
              'task name ("use", "handover", ...); "auto" takes the intent from the context'),
        Param("radius", "length", 0.03, "beyond this distance from the cloud p = 0", 0.0, 0.5,
              low_open=True),
        Param("sharpness", "number", 200.0, "slope of the logit per metre", 0.0, None,
              low_open=True),
    )
