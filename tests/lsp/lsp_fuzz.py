"""Mutated documents through a live server: didChange, then hover, completion and definition at
random positions. Shared by the fast test, the slow test and `benchmarks/fuzz_lsp.py`.

A crash is any error the server reports: an internal error answering a request, an error shown
for a notification, or no answer within the timeout.
"""

from __future__ import annotations

import os
import random
import resource
import subprocess
import sys
from collections import Counter
from pathlib import Path

from lsp_harness import Session

ROOT = Path(__file__).parents[2]
SEEDS = [p.read_text(encoding="utf-8") for p in sorted((ROOT / "rules").glob("*.grace"))]
SEEDS += [
    p.read_text(encoding="utf-8")
    for p in sorted((ROOT / "tests/lang/fixtures").glob("*.grace"))
    if p.name != "not_utf8__invalid.grace"
]
TOKENS = [
    "criterion", "priority", "use", "optimize", "hierarchy", "and", "=", "(", ")", ",", ":",
    ".", '"', "#", "\n", "\r", "\r\n", "\t", "\f", "\x0b", "\u2028", "1", "-2.5e3", "mm", "deg",
    "true", '"x.grace"', "\\", "é", "𝄞", "\x00", "priority 1:", "stability.net()",
    "collision.boxes(clearance = ", "optimize grace(", "9" * 30, "1e999", 'use "common.grace"\n',
    'use "use.grace"\n', 'use "."\n', 'use "/"\n', 'use "/dev/null"\n', 'use ""\n',
    'use "', 'use "../', "require ", " when ", "task = ", 'kind = "knife"', " or ", " >= ",
    "0.95", "(", 'priority 3: a when task = "use"\n',
]  # fmt: skip
SPECIAL = ['use "/dev/zero"\n', 'use "/dev/urandom"\n', 'use "fifo.grace"\n']


def special_files_refused() -> bool:
    """Whether `use` of /dev/zero and of a FIFO ends in a diagnostic (the loader reads only
    regular files of bounded size), tried in a child with 1 GiB of memory and 20 s."""
    probe = (
        "import os, sys, tempfile\n"
        "from gracelang.compiler.frontend import analyze_source\n"
        "folder = tempfile.mkdtemp(); os.mkfifo(os.path.join(folder, 'fifo.grace'))\n"
        "for use in ('/dev/zero', 'fifo.grace'):\n"
        "    a = analyze_source(f'use \"{use}\"\\npriority 1: s\\n', 'p.grace', folder)\n"
        "    assert any(d.severity == 'error' for d in a.diagnostics)\n"
    )

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    try:
        done = subprocess.run(
            [sys.executable, "-c", probe], preexec_fn=limit, capture_output=True, timeout=20
        )
    except subprocess.TimeoutExpired:
        return False
    return done.returncode == 0


def mutate(rng: random.Random, special: bool) -> str:
    text = rng.choice(SEEDS)
    tokens = TOKENS + SPECIAL if special else TOKENS
    for _ in range(rng.choice([0, 1, 1, 2, 3, 6])):  # some left whole, to hover what parses
        kind = rng.choice(["delete", "insert", "insert", "bytes", "unicode", "lines"])
        at = rng.randint(0, len(text))
        if kind == "delete":
            text = text[:at] + text[at + rng.randint(1, 20) :]
        elif kind == "insert":
            text = text[:at] + rng.choice(tokens) + text[at:]
        elif kind == "bytes":  # arbitrary bytes, read as Latin-1: every code point below 256
            text = text[:at] + rng.randbytes(rng.randint(1, 8)).decode("latin-1") + text[at:]
        elif kind == "unicode":  # any code point, lone surrogates included
            piece = "".join(chr(rng.randrange(0x110000)) for _ in range(rng.randint(1, 4)))
            text = text[:at] + piece + text[at:]
        else:
            lines = text.split("\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            if rng.random() < 0.5:
                del lines[i]
            text = "\n".join(lines)
    return text


def run(session: Session, folder: Path, documents: int, seed: int, special: bool) -> Counter:
    """Send `documents` mutated texts; returns the counts of what was sent and answered."""
    if special and not (folder / "fifo.grace").exists():
        os.mkfifo(folder / "fifo.grace")
    rng = random.Random(seed)
    uri = (folder / "fuzz.grace").as_uri()
    counts: Counter = Counter()
    session.open(uri, SEEDS[0], version=0)
    for version in range(1, documents + 1):
        text = mutate(rng, special)
        published = session.change(uri, text, version)
        counts["documents"] += 1
        counts["diagnostics"] += len(published.diagnostics)
        lines = text.split("\n")
        for _ in range(3):
            line = rng.randint(0, len(lines))
            character = rng.randint(0, len(lines[line]) + 3 if line < len(lines) else 5)
            request = rng.choice(["hover", "completion", "definition"])
            answer = getattr(session, request)(uri, line, character)
            counts[request] += 1
            counts[f"{request} answered"] += bool(answer)
    assert not session.errors, session.errors
    return counts
