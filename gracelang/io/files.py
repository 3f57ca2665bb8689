"""File handling the formats share: atomic writes, and opening files with errors that name them."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from gracelang.errors import GraspFormatError


@contextmanager
def atomic_write(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside `path`; rename it over `path` only if the block succeeds,
    so that a failed or interrupted write never leaves a half-written grasp file."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def require_file(path: Path) -> None:
    if not path.is_file():
        raise GraspFormatError(path, "no such file")


def load_json(path: Path) -> object:
    require_file(path)
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise GraspFormatError(path, f"not JSON ({e.msg})", f"line {e.lineno}") from e
    except UnicodeDecodeError as e:
        raise GraspFormatError(path, "not a text file", expected="UTF-8 JSON") from e


def write_json(path: Path, data: object) -> None:
    with atomic_write(path) as tmp:
        tmp.write_text(json.dumps(data), encoding="utf-8")


def open_npz(path: Path, allow_pickle: bool = False) -> np.lib.npyio.NpzFile:
    """np.load of an .npz archive (its keys are listed without unpickling anything)."""
    require_file(path)
    try:
        npz = np.load(path, allow_pickle=allow_pickle)
    except (OSError, ValueError, EOFError) as e:
        raise GraspFormatError(path, "not an .npz archive", expected="numpy's savez format") from e
    if isinstance(npz, np.ndarray):
        raise GraspFormatError(path, "a single .npy array, not an .npz archive")
    return npz


def load_npy(path: Path, mmap: bool = False) -> np.ndarray:
    """np.load of a numeric .npy array (memory-mapped: only its header is read)."""
    require_file(path)
    with open(path, "rb") as f:
        magic = f.read(6)
    if magic != b"\x93NUMPY":
        zipped = magic.startswith(b"PK")
        raise GraspFormatError(
            path,
            "an .npz archive, not a single .npy array" if zipped else "not an .npy array",
            expected="numpy's save format",
        )
    try:
        return np.load(path, mmap_mode="r" if mmap else None, allow_pickle=False)
    except ValueError as e:
        if "allow_pickle" in str(e) or "Python objects" in str(e):
            raise GraspFormatError(
                path, "an array of Python objects (a pickle)", expected="a numeric array"
            ) from e
        raise GraspFormatError(path, "not an .npy array", expected="numpy's save format") from e
    except (OSError, EOFError) as e:
        raise GraspFormatError(path, "not an .npy array", expected="numpy's save format") from e


def npz_array(npz: np.lib.npyio.NpzFile, path: Path, key: str) -> np.ndarray:
    """npz[key], or a GraspFormatError that lists the keys the archive has."""
    if key not in npz.files:
        raise GraspFormatError(path, f"no key '{key}' (keys: {', '.join(npz.files) or 'none'})")
    try:
        return npz[key]
    except ValueError as e:
        raise GraspFormatError(
            path, "an array of Python objects (a pickle)", f"key '{key}'", "a numeric array"
        ) from e


def save_npz(path: Path, arrays: Mapping[str, Any], compressed: bool = False) -> None:
    """np.savez into `path` atomically (through a file object: np.savez would add .npz).

    Values are arrays, or dicts of arrays (Contact-GraspNet's layout, saved as pickles)."""
    save = np.savez_compressed if compressed else np.savez
    with atomic_write(path) as tmp, open(tmp, "wb") as f:
        save(f, allow_pickle=True, **arrays)


def json_array(value: object, path: Path, where: str, expected: str) -> np.ndarray:
    """A JSON list of numbers as float64, or a GraspFormatError naming the key."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (ValueError, TypeError) as e:
        raise GraspFormatError(path, "not an array of numbers", where, expected) from e


def json_key(data: object, key: str, path: Path, where: str = "") -> object:
    """data[key] of a JSON object, or a GraspFormatError naming the missing key."""
    if not isinstance(data, dict):
        raise GraspFormatError(path, f"a JSON {type(data).__name__}", where or None, "an object")
    if key not in data:
        keys = ", ".join(map(str, data)) or "none"
        raise GraspFormatError(path, f"no key '{where + key}' (keys: {keys})")
    return data[key]
