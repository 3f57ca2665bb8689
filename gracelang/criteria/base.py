"""The criterion base class: one method that turns a batch of grasps into logits."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, ClassVar

from gracelang.errors import BackendError
from gracelang.schema.params import Param

if TYPE_CHECKING:
    import torch

    from gracelang.context import Context


class Criterion(ABC):
    """A predicate on a grasp whose probability is `sigmoid(logits(...))`.

    Subclasses declare `params` (their schema) and implement `logits`. Registration sets `name`.
    Parameter values arrive in SI, already checked by the compiler; defaults fill the rest.
    """

    name: ClassVar[str] = ""
    params: ClassVar[tuple[Param, ...]] = ()

    def __init__(self, **values: Any) -> None:
        known = {p.name for p in self.params}
        unknown = sorted(set(values) - known)
        if unknown:
            raise BackendError(self.name, f"unknown parameters {unknown}; valid: {sorted(known)}")
        settings = {p.name: p.default for p in self.params}
        settings.update(values)
        missing = [p.name for p in self.params if p.required and settings[p.name] is None]
        if missing:
            raise BackendError(self.name, f"missing required parameters {missing}")
        self.settings: Mapping[str, Any] = MappingProxyType(settings)

    @abstractmethod
    def logits(self, T_world_grasp: torch.Tensor, context: Context) -> torch.Tensor:
        """Logits (B,) for grasps `T_world_grasp` (B, 4, 4), differentiable w.r.t. the grasps."""

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.settings.items())
        return f"{type(self).__name__}({args})"
