"""Mutated documents through the language server, in-process over pipes with pygls's client.

Each document is a didChange (whole text) followed by three requests at random positions (hover,
completion or definition); any internal error, error message or missing answer stops the run.
`use` of special files (/dev/zero, /dev/urandom, a FIFO) is mixed in when the loader refuses
them (issue 16), else reported as skipped.
Run: python benchmarks/fuzz_lsp.py [--documents 10000] [--seed 0]
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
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
        start = time.perf_counter()
        try:
            counts = lsp_fuzz.run(session, workspace, args.documents, args.seed, special)
        finally:
            session.close()
        seconds = time.perf_counter() - start
    print(f"machine: {machine()}")
    print(f"special files in use: {'mixed in' if special else 'skipped (loader reads them)'}")
    requests = sum(counts[k] for k in ("hover", "completion", "definition"))
    print(f"{counts['documents']} documents, {requests} requests, 0 server errors, {seconds:.1f} s")
    for key in sorted(counts):
        print(f"  {key:<22} {counts[key]}")


if __name__ == "__main__":
    main()
