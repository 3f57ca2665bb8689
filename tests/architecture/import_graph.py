"""The import graph of the package, read from the source (no module is imported).

Every `import gracelang.X...` and `from gracelang.X... import ...` counts, at module level or
inside a function (a deferred import is still a dependency); imports under `if TYPE_CHECKING:`
do not (they never run).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "gracelang"


@dataclass(frozen=True)
class Import:
    source: str  # importing module, e.g. "gracelang.compiler.lower"
    target: str  # imported module, e.g. "gracelang.optim.methods"
    where: str  # "path:line" for messages


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def stage_of(module: str) -> str:
    """`gracelang.compiler.lower` -> `compiler`; `gracelang` itself -> `gracelang`."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "gracelang"


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    skipped: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skipped |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    return skipped


def _targets(node: ast.AST, modules: set[str]) -> list[str]:
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.startswith("gracelang")]
    if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
        if not node.module.startswith("gracelang"):
            return []
        subs = [f"{node.module}.{a.name}" for a in node.names]
        return [s for s in subs if s in modules] or [node.module]
    return []


def imports() -> list[Import]:
    """Every runtime import of one gracelang module by another."""
    files = sorted(PACKAGE.rglob("*.py"))
    modules = {module_name(f) for f in files}
    found: list[Import] = []
    for path in files:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        skipped = _type_checking_nodes(tree)
        source = module_name(path)
        for node in ast.walk(tree):
            if id(node) in skipped:
                continue
            for target in _targets(node, modules):
                where = f"{path.relative_to(PACKAGE.parent)}:{getattr(node, 'lineno', 0)}"
                found.append(Import(source, target, where))
    return found
