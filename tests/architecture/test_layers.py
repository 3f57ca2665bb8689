"""The layering of docs/architecture.md as a table of allowed arrows, checked on the real imports.

A stage may import itself, the stages its row names and the shared leaf modules; nothing else.
Adding a stage means adding its row here (and to docs/architecture.md); an arrow against the
table, or an import cycle between modules, fails with the file and line of the import.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable

import pytest
from import_graph import PACKAGE, Import, imports, stage_of

# Leaf modules every stage may use: the error hierarchy, the Context data type, the lazy-export
# helper, the torch thread setting and the user cache folder. They import nothing of ours but
# `errors` (and `context` the robot descriptions, a stage that imports nothing of ours but
# `errors`).
SHARED = {"errors", "context", "lazy", "threads", "cache"}

ALLOWED: dict[str, set[str]] = {
    "gracelang": set(),  # the public API: names resolved lazily (gracelang/lazy.py)
    # cli's check/fmt/explain/backends/lsp use lang, compiler, schema and lsp only; io: the
    # format catalog (plain data) for rank's and run's --format/--export choices
    "cli": {
        "gracelang",
        "runner",
        "explanation",
        "service",
        "sensor",
        "ruletests",
        "experiments",
        "intent",
        "lang",
        "compiler",
        "schema",
        "lsp",
        "report",  # `gracec view` serves a run's report.html
        "io",
        "shipped_rules",  # a rules argument may name a shipped file; `gracec rules`, `init`
        "robots",  # `gracec robots`
        "training",  # `gracec train`
    },
    # the jobs: the one place that joins sim and optim
    # runner -> criteria: compare reports the part a grasp holds (criteria.intention.grasped_part)
    # runner -> robots: the default robot of the jobs
    "runner": {
        "optim",
        "sim",
        "scenes",
        "io",
        "intent",
        "compiler",
        "sampling",
        "artifacts",
        "explanation",
        "sensor",
        "report",
        "criteria",
        "robots",
    },
    # what a run writes: the staged folder, report.json, grasp files, report.html, pictures
    "artifacts": {"optim", "compiler", "io", "report", "geometry"},
    # what results say: tables, trade-offs, infeasibility, moves (reads results, runs nothing)
    "explanation": {"optim", "compiler", "artifacts", "report", "geometry"},
    # the warm grasp service: perceives and optimizes through the pipeline's stages
    "service": {"runner", "optim", "compiler", "sim", "robots"},
    # a real sensor's cloud or depth image as a Context
    "sensor": {"io", "geometry", "sampling"},
    # robots: the robot a sweep's trials model and execute with
    "experiments": {"runner", "compiler", "scenes", "shipped_rules", "robots"},
    # rule-file tests: cases run as main jobs; criteria: the part a grasp holds
    "ruletests": {"runner", "criteria", "shipped_rules"},
    "training": {"sim", "scenes", "criteria", "geometry", "robots"},
    "lsp": {"gracelang", "lang", "compiler", "schema"},  # gracelang: __version__ only
    "client": set(),  # the grasp service's client: the standard library only
    "shipped_rules": set(),  # where the shipped .grace files are, and rules names
    "optim": {"compiler", "sampling", "geometry", "schema"},
    "compiler": {"lang", "schema", "criteria"},  # criteria: the registry, when evaluating
    "criteria": {"geometry", "schema", "robots"},  # robots: the arm and gripper modelled
    "intent": {"criteria"},  # the task table: the tasks the criteria support
    "sampling": {"geometry"},
    "sim": {"scenes", "geometry", "robots"},  # robots: the executed robot from its description
    "scenes": {"geometry"},
    "io": {"geometry"},
    "report": {"geometry"},
    "lang": {"schema"},
    "schema": set(),
    "geometry": {"robots"},  # the gripper's numbers come from the robot's description
    "robots": set(),  # robot descriptions: the standard library only
    **{leaf: set() for leaf in SHARED - {"errors"}},
    "context": {"robots"},  # Context.robot_description
    "errors": set(),
}


def violations(found: Iterable[Import]) -> list[str]:
    """Each import of a stage its row does not allow, as `where: source -> target`."""
    bad = []
    for imp in found:
        source, target = stage_of(imp.source), stage_of(imp.target)
        if source == target or target in SHARED - {source}:
            continue
        if target not in ALLOWED.get(source, set()):
            bad.append(f"{imp.where}: {source} -> {target} ({imp.source} imports {imp.target})")
    return bad


def cycles(found: Iterable[Import]) -> list[list[str]]:
    """The import cycles between modules: strongly connected components of size > 1."""
    graph: dict[str, set[str]] = defaultdict(set)
    for imp in found:
        if imp.source != imp.target and not imp.source.startswith(imp.target + "."):
            graph[imp.source].add(imp.target)  # a module importing its own package is no cycle
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found_cycles: list[list[str]] = []

    def visit(node: str) -> None:  # Tarjan's algorithm
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in graph.get(node, ()):
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                found_cycles.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found_cycles


def test_every_stage_folder_has_a_row() -> None:
    stages = {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").is_file()}
    stages |= {p.stem for p in PACKAGE.glob("*.py") if p.stem not in ("__init__", "__main__")}
    assert stages - set(ALLOWED) == set(), "add the new stage to ALLOWED and docs/architecture.md"


def test_imports_follow_the_layering() -> None:
    assert violations(imports()) == []


def test_no_import_cycles() -> None:
    assert cycles(imports()) == []


# Arrows against the layering, each of which must be caught.
@pytest.mark.parametrize(
    ("source", "target"),
    [
        ("gracelang.compiler.lower", "gracelang.optim.methods"),  # the compiler loading torch
        ("gracelang.optim.optimize", "gracelang.lang.values"),  # optim reaching into the language
        ("gracelang.criteria.stability.training", "gracelang.sim.floating"),  # training in criteria
        ("gracelang.criteria.stability.training", "gracelang.scenes.objects"),
        ("gracelang.sim.execute", "gracelang.optim.optimize"),  # sim never imports the optimizer
        ("gracelang.criteria.collision.boxes", "gracelang.sim.world"),  # criteria never PyBullet
        ("gracelang.lang.checks", "gracelang.criteria.registry"),  # lang sees lookups only
        ("gracelang.robots.load", "gracelang.geometry.se3"),  # descriptions load no numerics
    ],
)
def test_each_reviewed_arrow_would_fail(source: str, target: str) -> None:
    assert violations([Import(source, target, "x.py:1")]) != []


def test_a_cycle_such_as_the_sentence_reader_s_would_fail() -> None:
    found = [
        Import("gracelang.intent.embedding", "gracelang.intent.parser", "a.py:1"),
        Import("gracelang.intent.parser", "gracelang.intent.embedding", "b.py:1"),
    ]
    assert cycles(found) == [["gracelang.intent.embedding", "gracelang.intent.parser"]]
