"""The procedural object library: part-labelled meshes generated in code, one call per kind."""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable

from gracelang.errors import GraceRuntimeError
from gracelang.scenes.objects.parts import PART_VOCABULARY, ConvexPiece, PartedObject
from gracelang.scenes.objects.utensils import (
    fork,
    knife,
    scissors,
    screwdriver,
    spatula,
    spoon,
    wooden_spoon,
)
from gracelang.scenes.objects.vessels import bottle, bowl, box_object, can, mug, pan

GENERATORS: dict[str, Callable[..., PartedObject]] = {
    "mug": mug,
    "pan": pan,
    "spatula": spatula,
    "scissors": scissors,
    "fork": fork,
    "knife": knife,
    "spoon": spoon,
    "wooden_spoon": wooden_spoon,
    "bowl": bowl,
    "bottle": bottle,
    "can": can,
    "box": box_object,
    "screwdriver": screwdriver,
}
KINDS = tuple(sorted(GENERATORS))


class UnknownObjectError(GraceRuntimeError):
    """An object kind or one of its parameters does not exist."""


def object_params(kind: str) -> dict[str, float]:
    """The size parameters of a kind with their defaults [m]."""
    signature = inspect.signature(GENERATORS[kind])
    return {name: p.default for name, p in signature.parameters.items()}


def make_object(kind: str, **params: float) -> PartedObject:
    """Build one object of a kind; `params` override its default sizes [m]."""
    if kind not in GENERATORS:
        raise UnknownObjectError(f"unknown object kind '{kind}'; known kinds: {', '.join(KINDS)}")
    allowed = object_params(kind)
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise UnknownObjectError(
            f"object kind '{kind}' has no parameter {', '.join(unknown)}; "
            f"its parameters: {', '.join(allowed) or 'none'}"
        )
    return _cached(kind, tuple(sorted(params.items())))


@functools.lru_cache(maxsize=256)
def _cached(kind: str, items: tuple[tuple[str, float], ...]) -> PartedObject:
    # Objects are immutable, so worlds share them; hulls are computed once per kind and size.
    return GENERATORS[kind](**dict(items))


__all__ = [
    "GENERATORS",
    "KINDS",
    "PART_VOCABULARY",
    "ConvexPiece",
    "PartedObject",
    "UnknownObjectError",
    "make_object",
    "object_params",
]
