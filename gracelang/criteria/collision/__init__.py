"""Collision criteria: does the gripper stay clear of the environment?"""

from gracelang.criteria.collision.boxes import BoxesCollision
from gracelang.criteria.collision.exact import ExactCollision

__all__ = ["BoxesCollision", "ExactCollision"]
