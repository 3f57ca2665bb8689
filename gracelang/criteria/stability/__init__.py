"""Stability criteria: will the grasp hold the object?"""

from gracelang.criteria.stability.antipodal import AntipodalStability
from gracelang.criteria.stability.net import NetStability

__all__ = ["AntipodalStability", "NetStability"]
