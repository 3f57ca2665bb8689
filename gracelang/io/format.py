"""What a grasp format declares: its name, files, reader, writer, and how to recognise it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from gracelang.io.graspset import GraspSet


@dataclass(frozen=True)
class Probe:
    """What can be learnt cheaply from a file with an ambiguous extension, to tell formats apart:
    the keys of an .npz archive or a JSON object, the shape of an .npy array."""

    keys: frozenset[str] = frozenset()
    shape: tuple[int, ...] | None = None
    json_list: bool = False  # the JSON's top level is a list
    nested: frozenset[str] = frozenset()  # "key/sub" for the JSON objects one level down


@dataclass(frozen=True)
class Format:
    """One grasp format. `read(path)` returns grasps in gracelang's grasp frame, in the file's
    own frame; `write(path, grasps, **opts)` writes them (None: the format is read-only)."""

    name: str
    description: str
    extensions: tuple[str, ...]  # with the dot, lower case; the first writer of one is its default
    read: Callable[[Path], GraspSet]
    write: Callable[..., None] | None
    matches: Callable[[Probe], bool] | None = None  # the content test for shared extensions
    camera_frame: bool = False  # poses in a camera frame: reading needs T_world_cam
    pickled: bool = False  # reading unpickles objects: only for files the user trusts
