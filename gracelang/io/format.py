"""What a grasp format declares: its name, files and frame, and where its code is.

Plain data: the CLI lists the formats (`--format` choices) without importing numpy; the format's
module is imported when a file is read or written.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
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
    """One grasp format. Its module's `reader(path)` returns grasps in gracelang's grasp frame
    (in the file's own frame); `writer(path, grasps, **opts)` writes them (None: read-only);
    `matcher(probe)` tells its files from others with the same extension."""

    name: str
    description: str
    extensions: tuple[str, ...]  # with the dot, lower case; the first writer of one is its default
    module: str  # in gracelang.io.formats
    reader: str = "read"
    writer: str | None = "write"
    matcher: str | None = None
    camera_frame: bool = False  # poses in a camera frame: reading needs T_world_cam
    pickled: bool = False  # reading unpickles objects: only for files the user trusts

    def read(self, path: Path) -> GraspSet:
        return self._function(self.reader)(path)

    def write(self, path: Path, grasps: GraspSet, **opts: Any) -> None:
        if self.writer is None:
            raise NotImplementedError(f"the {self.name} format is read-only")
        self._function(self.writer)(path, grasps, **opts)

    def matches(self, probe: Probe) -> bool:
        return self.matcher is not None and bool(self._function(self.matcher)(probe))

    def _function(self, name: str) -> Any:
        return getattr(importlib.import_module(f"gracelang.io.formats.{self.module}"), name)
