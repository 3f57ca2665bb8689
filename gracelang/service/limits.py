"""The service's caps on what one request may ask for (`gracec serve --limits`).

A request's effective parameters (the method's defaults, the rules file's `optimize` block, the
request's overrides) are checked against the caps before anything runs; one above a cap is
refused with 422 `over-limit`, naming the cap. Refusing, rather than cutting the request to the
cap, keeps every answer the answer to the request as sent: a robot that asks for 100,000
samples learns that it will not get them, instead of receiving grasps that look like what it
asked for. Format: docs/service.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

from gracelang.service.requests import LimitError

REQUEST_CAPS = ("batch", "trajectories")  # caps on the request itself, not on parameters


@dataclass(frozen=True)
class Limits:
    """The caps; each bounds the method parameter of its name (`batch`: contexts a request,
    `trajectories`: planned motions per context; both checked as the request is read)."""

    samples: int = 5_000  # grasps drawn (R; filter's n): grace's default is 50, filter's 1,000
    pool: int = 10_000  # the feasible pool's first draw (default 100)
    pool_max: int = 10_000  # the pool's growth (default 1,600)
    steps: int = 100  # outer iterations T (default 10)
    deadline: float = 30.0  # [s] the longest time budget a request may ask for
    batch: int = 16  # targets or clouds in one request
    trajectories: int = 10  # best grasps per context whose arm motion is planned (~0.5-2 s each)

    def check(self, params: Mapping[str, Any]) -> None:
        """Raise `LimitError` for the first parameter above its cap."""
        for f in fields(self):
            cap, value = getattr(self, f.name), params.get(f.name)
            if f.name in REQUEST_CAPS or not isinstance(value, int | float):
                continue
            if value > cap:
                raise LimitError(
                    f"{f.name} = {value:g} is over the service's cap of {cap:g} "
                    f"(gracec serve --limits {f.name}=N)"
                )

    @classmethod
    def parse(cls, text: str) -> Limits:
        """`samples=2000,steps=50`: the defaults with those caps changed; ValueError if bad."""
        limits = cls()
        names = {f.name: f for f in fields(cls)}
        for item in filter(None, (part.strip() for part in text.split(","))):
            name, sep, value = item.partition("=")
            name = name.strip()
            if not sep or name not in names:
                raise ValueError(f"{item!r}: give NAME=VALUE with NAME one of {', '.join(names)}")
            try:
                number: float = float(value) if name == "deadline" else int(value)
            except ValueError:
                raise ValueError(f"{item!r}: {value!r} is not a number") from None
            if number <= 0:
                raise ValueError(f"{item!r}: a cap must be > 0")
            limits = replace(limits, **{name: number})  # type: ignore[arg-type]
        return limits

    def as_dict(self) -> dict[str, float]:
        return {f.name: getattr(self, f.name) for f in fields(self)}
