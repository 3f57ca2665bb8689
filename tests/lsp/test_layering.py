"""The server's imports of gracelang (DESIGN.md §2): `lang`, the compiler's front end and
`schema` only; the criteria registry only through `compiler.frontend.default_backends()`."""

from __future__ import annotations

import ast
from pathlib import Path

import gracelang.lsp

PACKAGE = Path(gracelang.lsp.__file__).parent
ALLOWED = ("gracelang.lang", "gracelang.compiler.frontend", "gracelang.schema", "gracelang.errors")


def imports_of(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
    return found


def test_the_server_imports_only_its_allowed_stages() -> None:
    for path in sorted(PACKAGE.glob("*.py")):
        for name in imports_of(path):
            if not name.startswith("gracelang.") or name.startswith("gracelang.lsp"):
                continue
            assert name.startswith(ALLOWED), f"{path.name} imports {name}"


def test_the_rule_catches_a_direct_use_of_the_registry(tmp_path: Path) -> None:
    bad = tmp_path / "bad.py"
    bad.write_text("from gracelang.criteria.registry import REGISTRY\n", encoding="utf-8")
    assert not any(name.startswith(ALLOWED) for name in imports_of(bad))
