"""What a sentence asks for: the one result type of every intent reader."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Intent:
    """What a sentence asks for.

    `task` is a task the criteria support ("use", "handover") or None; `status` says why:
    "ok", "unsupported" (it asks for another task, named in `asks`) or "unclear". `confidence`
    is how sure the reader is of that reading (0 when it read nothing); `evidence` lists the
    words that decided; `reason` says it in a sentence.
    """

    task: str | None
    object: str | None
    confidence: float
    evidence: tuple[str, ...]
    reason: str
    status: str = "ok"
    asks: str | None = None

    def to_json(self) -> str:
        data = asdict(self)
        data["evidence"] = list(self.evidence)
        return json.dumps(data, indent=2)
