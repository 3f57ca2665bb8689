"""Files inside installed packages, as robot descriptions and URDFs refer to them.

`package:NAME/PATH` in a description and `package://NAME/PATH` in a URDF name a file of an
installed package: a Python package's folder (`airo_models`), or a data package installed under
`cmeel.prefix/share/NAME` (example-robot-data) or `share/NAME`. Nothing is imported to find it.
"""

from __future__ import annotations

import importlib.util
import sys
from functools import lru_cache
from pathlib import Path

from gracelang.robots.errors import RobotError

PREFIX = "package:"


def _candidates(name: str) -> list[Path]:
    found: list[Path] = []
    module = name.replace("-", "_")
    if module.isidentifier():
        try:
            spec = importlib.util.find_spec(module)
        except (ImportError, ValueError):
            spec = None
        if spec is not None and spec.submodule_search_locations:
            found.extend(Path(p) for p in spec.submodule_search_locations)
    for base in (*sys.path, sys.prefix):
        for share in ("cmeel.prefix/share", "share"):
            found.append(Path(base or ".") / share / name)
    return found


@lru_cache(maxsize=64)
def _find(name: str) -> Path | None:
    return next((f.resolve() for f in _candidates(name) if f.is_dir()), None)


def package_folder(name: str, where: str) -> Path:
    """The folder of the installed package `name`; RobotError naming `where` if there is none."""
    folder = _find(name)
    if folder is not None:
        return folder
    raise RobotError(f"{where}: package {name!r} is not installed (pip install {name})")


def resolve_file(reference: str, relative_to: Path, where: str) -> Path:
    """A description's file reference: `package:NAME/PATH`, absolute, or relative to the
    description's folder. RobotError naming `where` when the file is not there."""
    if reference.startswith(PREFIX):
        name, _, rest = reference[len(PREFIX) :].lstrip("/").partition("/")
        path = package_folder(name, where) / rest
    else:
        path = Path(reference).expanduser()
        if not path.is_absolute():
            path = relative_to / path
    path = path.resolve()
    if not path.is_file():
        raise RobotError(f"{where}: no such file: {path}")
    return path
