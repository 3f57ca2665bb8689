"""Scenes: built-in TOML scene files, their typed model and loader, and the object library."""

from gracelang.scenes.loader import (
    FIXTURE_TYPES,
    SceneError,
    builtin_scenes,
    load_scene,
    parse_scene,
)
from gracelang.scenes.model import CameraSpec, FixtureSpec, ObjectSpec, RobotSpec, Scene
from gracelang.scenes.objects import KINDS, PartedObject, make_object
from gracelang.scenes.summary import describe_scene

__all__ = [
    "FIXTURE_TYPES",
    "KINDS",
    "CameraSpec",
    "FixtureSpec",
    "ObjectSpec",
    "PartedObject",
    "RobotSpec",
    "Scene",
    "SceneError",
    "builtin_scenes",
    "describe_scene",
    "load_scene",
    "make_object",
    "parse_scene",
]
