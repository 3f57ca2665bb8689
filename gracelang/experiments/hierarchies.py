"""Hierarchies of the experiments: rules files, with criteria removed for ablations.

The experiments name rules files (`sec.grace`, `sce.grace`, ...) so that they follow every change
of those files, stability included once it lands. Removing criteria happens on the compiled
spec, not on the text: the remaining criteria keep their levels' order and parameters, and a
level left empty disappears (S; E and C without S is the one-level E and C).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from pathlib import Path

from gracelang import shipped_rules
from gracelang.compiler import HierarchySpec, Level, analyze_file
from gracelang.compiler.hierarchy import Hierarchy
from gracelang.errors import GraceRuntimeError

PACKAGE_ROOT = Path(__file__).resolve().parents[2]  # the source checkout holding gracelang/


def default_rules_dir() -> Path:
    """The shipped rules: the installed package's, or `rules/` of a source checkout."""
    return shipped_rules.folder()


def resolve_rules(name: str, rules_dir: str | Path | None = None) -> Path:
    """The rules file `name`: a path as given if it exists, else in `rules_dir` (or the default)."""
    given = Path(name)
    if given.is_file():
        return given.resolve()
    folder = Path(rules_dir) if rules_dir is not None else default_rules_dir()
    path = folder / name
    if not path.is_file():
        raise GraceRuntimeError(
            f"rules file '{name}' not found in {folder}; pass the folder holding the "
            f"rules files (rules_dir=..., gracec bench --rules-dir DIR)"
        )
    return path.resolve()


def derive_spec(spec: HierarchySpec, drop: tuple[str, ...]) -> HierarchySpec:
    """`spec` without the criteria named in `drop`; names it does not have are an error."""
    unknown = sorted(set(drop) - set(spec.criterion_names))
    if unknown:
        raise GraceRuntimeError(
            f"hierarchy '{spec.name}' has no criterion {unknown} to remove; "
            f"criteria: {', '.join(spec.criterion_names)}"
        )
    levels: list[Level] = []
    for level in spec.levels:
        kept = tuple(c for c in level.criteria if c.name not in drop)
        if kept:
            levels.append(Level(len(levels) + 1, kept))
    if not levels:
        raise GraceRuntimeError(f"removing {sorted(drop)} leaves hierarchy '{spec.name}' empty")
    name = spec.name + ("_without-" + "-".join(sorted(drop)) if drop else "")
    return replace(spec, name=name, levels=tuple(levels))


@lru_cache(maxsize=32)
def load_spec(rules_path: str, drop: tuple[str, ...]) -> HierarchySpec:
    """The checked spec of `rules_path` without `drop` (cached: grids compile each file once)."""
    return derive_spec(analyze_file(rules_path).raise_for_errors(), drop)


@lru_cache(maxsize=32)
def load_hierarchy(rules_path: str, drop: tuple[str, ...]) -> Hierarchy:
    """A `Hierarchy` per (file, drop), kept for the worker's life so backends load once."""
    return Hierarchy(load_spec(rules_path, drop))
