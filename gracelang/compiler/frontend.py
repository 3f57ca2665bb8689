"""The compiler facade: source → checked spec → `Hierarchy`.

`analyze_*` never raises for problems in the source: it returns every diagnostic. `compile_*`
raises `GraceSyntaxError` / `GraceSemanticError` carrying all of them, and warnings ride along on
the result. The checker is given its schemas as lookups: `registry` for criterion backends
(default: the criteria registry, whose built-in schemas are data) and `methods` for `optimize`
(default: `gracelang.schema.methods`); neither imports a backend's libraries. The tasks, kinds
and parts that conditions may test come as `vocabulary` (default: the task table's, as data).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from gracelang.compiler.ir import HierarchySpec
from gracelang.compiler.lower import lower
from gracelang.compiler.vocabulary import default_vocabulary
from gracelang.errors import GraceSemanticError, GraceSourceError, GraceSyntaxError
from gracelang.lang.checks import CHECKS, CheckState
from gracelang.lang.conditions import Vocabulary
from gracelang.lang.diagnostics import Diagnostic, DiagnosticSink
from gracelang.lang.loader import Program, load_file, load_source
from gracelang.schema.methods import METHOD_LOOKUP
from gracelang.schema.params import SchemaLookup

if TYPE_CHECKING:
    from gracelang.compiler.hierarchy import Hierarchy
    from gracelang.criteria.registry import Registry


@dataclass(frozen=True)
class Analysis:
    """The outcome of checking: a spec when there were no errors, and all diagnostics."""

    spec: HierarchySpec | None
    diagnostics: tuple[Diagnostic, ...]
    sources: dict[str, str]
    syntax_failed: bool = False

    @property
    def ok(self) -> bool:
        return self.spec is not None

    def raise_for_errors(self) -> HierarchySpec:
        if self.spec is not None:
            return self.spec
        error = GraceSyntaxError if self.syntax_failed else GraceSemanticError
        raise error(self.diagnostics, self.sources)


def default_backends(registry: SchemaLookup | None = None) -> SchemaLookup:
    """`registry`, or the global criteria registry (loaded lazily, schemas without torch)."""
    if registry is not None:
        return registry
    from gracelang.criteria.registry import REGISTRY

    return REGISTRY


def _analyze(
    program: Program | None,
    sink: DiagnosticSink,
    sources: dict[str, str],
    registry: SchemaLookup | None,
    methods: SchemaLookup | None,
    vocabulary: Vocabulary | None = None,
) -> Analysis:
    if program is None or (sink.has_errors and not program.main.items):
        return Analysis(None, tuple(sink.sorted()), sources, syntax_failed=True)
    if sink.has_errors:  # a used file failed to load or parse: report that alone
        return Analysis(None, tuple(sink.sorted()), sources, syntax_failed=True)
    state = CheckState(
        program,
        default_backends(registry),
        methods or METHOD_LOOKUP,
        sink,
        vocabulary or default_vocabulary(),
    )
    for check in CHECKS:
        check(state)
    diagnostics = tuple(sink.sorted())
    if sink.has_errors:
        return Analysis(None, diagnostics, sources)
    return Analysis(lower(state), diagnostics, sources)


def analyze_source(
    text: str,
    path: str = "<string>",
    base_dir: str | Path | None = None,
    registry: SchemaLookup | None = None,
    methods: SchemaLookup | None = None,
    vocabulary: Vocabulary | None = None,
) -> Analysis:
    """Check `text`; `use` paths resolve against `base_dir` (default: the current folder)."""
    sink = DiagnosticSink()
    program = load_source(text, path, sink, Path(base_dir or "."))
    sources = program.sources if program else {path: text}
    return _analyze(program, sink, sources, registry, methods, vocabulary)


def analyze_file(
    path: str | Path,
    registry: SchemaLookup | None = None,
    methods: SchemaLookup | None = None,
    vocabulary: Vocabulary | None = None,
) -> Analysis:
    sink = DiagnosticSink()
    program, sources = load_file(path, sink)
    return _analyze(program, sink, sources, registry, methods, vocabulary)


def compile_source(
    text: str,
    path: str = "<string>",
    base_dir: str | Path | None = None,
    registry: SchemaLookup | None = None,
) -> Hierarchy:
    """Compile `.grace` text to a `Hierarchy`, raising with every diagnostic on errors."""
    from gracelang.compiler.hierarchy import Hierarchy

    spec = analyze_source(text, path, base_dir, registry).raise_for_errors()
    return Hierarchy(spec, _registry_of(registry))


def compile_file(path: str | Path, registry: SchemaLookup | None = None) -> Hierarchy:
    """Compile the `.grace` file at `path` to a `Hierarchy`."""
    from gracelang.compiler.hierarchy import Hierarchy

    spec = analyze_file(path, registry).raise_for_errors()
    return Hierarchy(spec, _registry_of(registry))


def _registry_of(lookup: SchemaLookup | None) -> Registry | None:
    """The lookup when it can also create backends (a `Registry`), else the global one."""
    from gracelang.criteria.registry import Registry

    return lookup if isinstance(lookup, Registry) else None


def use_paths(text: str, path: str = "<string>") -> list[tuple[str, int]]:
    """The `use` paths of `text` with their lines, as the loader will read them; [] when the
    text does not parse (the compiler then reports why). Reads no file: a caller that must keep
    a text's `use`s inside a folder checks them with this before compiling (`gracec serve`)."""
    from gracelang.lang import ast
    from gracelang.lang.parser import parse

    module, _ = parse(text, path)
    if module is None:
        return []
    return [(u.path.value, u.path.span.line) for u in module.of_type(ast.UseDecl)]


def render_error(error: GraceSourceError) -> str:
    """Every diagnostic of `error`, rendered with its source line and caret."""
    from gracelang.lang.diagnostics import render_all

    return render_all(error.diagnostics, error.sources)
