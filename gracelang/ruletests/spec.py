"""Rule-file tests as data: a TOML file of cases beside the rules, read and checked.

A rules file says what should matter; its tests say what must then happen on the scenes its
author cares about, so that reordering priorities cannot silently break a task:

    [[case]]
    name = "the pan by its rim where the handle is out of reach"
    rules = "../use.grace"            # relative to this file, or a shipped name
    scene = "conflict_tool"           # a built-in scene, a generated one or a scene file
    object = "pan"                    # optional: the scene's target by default
    say = "hand me the pan"           # optional: the task read from a sentence
    seeds = [0]                       # each seed is one run
    top = 10                          # the best grasps looked at and executed
    execute = false                   # optimize only (fast)
    fast = true                       # part of the quick subset (`gracec test --fast`)
    optimize = { samples = 20, steps = 3 }   # optional overrides of the optimizer
    expect = { part = "body", level = 2 }

Expectations (all optional, all must hold for every seed): `min_successes` (of the executed
`top`), `level` (the best grasp holds priorities 1..level), `part` (the part the best grasp
holds) with `part_share` (the share of the `top` best that hold it, default 0), `no_grasp`
(the run ends without a grasp to execute, e.g. a requirement no grasp meets).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from gracelang.errors import GraceError

CASE_KEYS = {
    "name", "rules", "scene", "object", "say", "seeds", "top", "execute", "fast", "optimize",
    "expect",
}  # fmt: skip
EXPECT_KEYS = {"min_successes", "level", "part", "part_share", "no_grasp"}


class RuleTestError(GraceError):
    """A rule-test file that cannot be read: the file, the key and what was expected."""

    def __init__(self, path: Path, where: str, message: str) -> None:
        super().__init__(f"{path}: {where}: {message}")
        self.path, self.where = path, where


@dataclass(frozen=True)
class Expect:
    min_successes: int | None = None
    level: int | None = None
    part: str | None = None
    part_share: float = 0.0
    no_grasp: bool | None = None


@dataclass(frozen=True)
class RuleCase:
    """One case of a rule-test file; run once per seed."""

    file: Path  # the test file it comes from
    name: str
    rules: str  # a path (relative to `file`'s folder already resolved) or a shipped name
    scene: str
    object: str | None = None
    say: str | None = None
    seeds: tuple[int, ...] = (0,)
    top: int = 10
    execute: bool = True
    fast: bool = False
    optimize: dict[str, Any] = field(default_factory=dict)
    expect: Expect = field(default_factory=Expect)


def load_cases(path: str | Path) -> list[RuleCase]:
    """The cases of one TOML file, every key checked (RuleTestError names file and key)."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise RuleTestError(path, "file", f"cannot read it ({e.strerror or e})") from e
    except tomllib.TOMLDecodeError as e:
        raise RuleTestError(path, "file", f"not TOML: {e}") from e
    unknown = set(data) - {"case"}
    if unknown:
        raise RuleTestError(path, sorted(unknown)[0], "unknown table; expected [[case]]")
    cases = data.get("case")
    if not isinstance(cases, list) or not cases:
        raise RuleTestError(path, "case", "no [[case]] tables")
    return [_case(path, k, raw) for k, raw in enumerate(cases)]


def _case(path: Path, k: int, raw: dict[str, Any]) -> RuleCase:
    where = f"case {k + 1}"
    unknown = set(raw) - CASE_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise RuleTestError(
            path, f"{where}.{key}", f"unknown key; keys: {', '.join(sorted(CASE_KEYS))}"
        )
    for key in ("name", "rules", "scene"):
        if not isinstance(raw.get(key), str) or not raw[key]:
            raise RuleTestError(path, f"{where}.{key}", "a non-empty string is required")
    where = f"case {raw['name']!r}"
    seeds = raw.get("seeds", [0])
    if not isinstance(seeds, list) or not seeds or not all(_is_int(s) and s >= 0 for s in seeds):
        raise RuleTestError(path, f"{where}.seeds", "a non-empty list of seeds (integers ≥ 0)")
    top = raw.get("top", 10)
    if not _is_int(top) or top < 1:
        raise RuleTestError(path, f"{where}.top", "an integer ≥ 1")
    for key in ("execute", "fast"):
        if not isinstance(raw.get(key, True), bool):
            raise RuleTestError(path, f"{where}.{key}", "true or false")
    for key in ("object", "say"):
        if key in raw and not isinstance(raw[key], str):
            raise RuleTestError(path, f"{where}.{key}", "a string")
    optimize = raw.get("optimize", {})
    if not isinstance(optimize, dict):
        raise RuleTestError(path, f"{where}.optimize", "a table of optimizer parameters")
    rules = raw["rules"]
    relative = path.parent / rules
    return RuleCase(
        file=path,
        name=raw["name"],
        rules=str(relative) if relative.is_file() else rules,
        scene=raw["scene"],
        object=raw.get("object"),
        say=raw.get("say"),
        seeds=tuple(seeds),
        top=top,
        execute=raw.get("execute", True),
        fast=raw.get("fast", False),
        optimize=dict(optimize),
        expect=_expect(path, where, raw.get("expect", {}), raw.get("execute", True)),
    )


def _expect(path: Path, where: str, raw: Any, execute: bool) -> Expect:
    if not isinstance(raw, dict) or not raw:
        raise RuleTestError(path, f"{where}.expect", "a table with at least one expectation")
    unknown = set(raw) - EXPECT_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise RuleTestError(
            path,
            f"{where}.expect.{key}",
            f"unknown; expectations: {', '.join(sorted(EXPECT_KEYS))}",
        )
    for key in ("min_successes", "level"):
        if key in raw and (not _is_int(raw[key]) or raw[key] < 0):
            raise RuleTestError(path, f"{where}.expect.{key}", "an integer ≥ 0")
    if "min_successes" in raw and not execute:
        raise RuleTestError(path, f"{where}.expect.min_successes", "needs execute = true")
    if "part" in raw and not isinstance(raw["part"], str):
        raise RuleTestError(path, f"{where}.expect.part", "a part name")
    share = raw.get("part_share", 0.0)
    if not isinstance(share, int | float) or not 0 <= share <= 1 or ("part" not in raw and share):
        raise RuleTestError(path, f"{where}.expect.part_share", "a share in [0, 1], with part")
    if "no_grasp" in raw and not isinstance(raw["no_grasp"], bool):
        raise RuleTestError(path, f"{where}.expect.no_grasp", "true or false")
    return Expect(
        raw.get("min_successes"), raw.get("level"), raw.get("part"), float(share),
        raw.get("no_grasp"),
    )  # fmt: skip


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def find_test_files(paths: list[str | Path]) -> list[Path]:
    """The .toml files named, and those inside the folders named (sorted, recursively)."""
    found: list[Path] = []
    for given in map(Path, paths):
        if given.is_dir():
            found += sorted(given.rglob("*.toml"))
        elif given.is_file():
            found.append(given)
        else:
            raise RuleTestError(given, "path", "no such file or folder")
    return found
