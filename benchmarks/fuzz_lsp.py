"""Mutated documents through the language server, in-process over pipes with pygls's client.

Each document is a didChange (whole text) followed by three requests at random positions (hover,
completion or definition); any internal error, error message or missing answer stops the run.
`use` of special files (/dev/zero, /dev/urandom, a FIFO) is mixed in when the loader refuses
them, else reported as skipped.
Run: python benchmarks/fuzz_lsp.py [--documents 10000] [--seed 0]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1] / "tests/lsp"))
import lsp_fuzz
from lsp_harness import Session

ROOT = Path(__file__).parents[1]


def machine() -> str:
    """The machine line of the other benchmarks, without loading torch (the server does not)."""
    cpu = platform.processor() or platform.machine()
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def round_trips(session: Session, workspace: Path, repeats: int) -> tuple[float, float]:
    """Median seconds of a change until its diagnostics arrive, and of a completion request."""
    path = workspace / "use.grace"
    text = path.read_text(encoding="utf-8")
    session.open(path.as_uri(), text, version=0)
    changes, completions = [], []
    for version in range(1, repeats + 1):
        start = time.perf_counter()
        session.change(path.as_uri(), text + "#" * (version % 2), version)
        changes.append(time.perf_counter() - start)
        start = time.perf_counter()
        session.completion(path.as_uri(), 4, len("criterion by_handle = intention.region("))
        completions.append(time.perf_counter() - start)
    return statistics.median(changes), statistics.median(completions)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--documents", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    special = lsp_fuzz.special_files_refused()
    with tempfile.TemporaryDirectory() as folder:
        workspace = Path(folder)
        for path in (ROOT / "rules").glob("*.grace"):
            shutil.copy(path, workspace / path.name)
        session = Session(workspace)
        try:
            change, complete = round_trips(session, workspace, repeats=200)
            start = time.perf_counter()
            counts = lsp_fuzz.run(session, workspace, args.documents, args.seed, special)
            seconds = time.perf_counter() - start
        finally:
            session.close()
    print(f"machine: {machine()}")
    print(f"rules/use.grace: didChange -> publishDiagnostics {change * 1e3:.1f} ms, ", end="")
    print(f"completion {complete * 1e3:.1f} ms (median of 200 round trips)")
    print(f"special files in use: {'mixed in' if special else 'skipped (loader reads them)'}")
    requests = sum(counts[k] for k in ("hover", "completion", "definition"))
    print(f"{counts['documents']} documents, {requests} requests, 0 server errors, {seconds:.1f} s")
    for key in sorted(counts):
        print(f"  {key:<22} {counts[key]}")


if __name__ == "__main__":
    main()
