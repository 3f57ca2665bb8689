"""Criterion backends: the base class, the registry, and the built-in families."""

from gracelang.criteria.base import Criterion
from gracelang.criteria.registry import REGISTRY, Registry, register

__all__ = ["REGISTRY", "Criterion", "Registry", "register"]
