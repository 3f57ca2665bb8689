"""Intention criteria: does the grasp suit what the user wants to do with the object?"""

from gracelang.criteria.intention.region import RegionIntention

__all__ = ["RegionIntention"]
