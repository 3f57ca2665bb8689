"""Fuzz the language tools: many inputs through `check` (analyze_source) and `fmt`, counted.

    PYTHONPATH=. python benchmarks/fuzz_language.py [--inputs 10000] [--seed 0]

Inputs: generated programs (random names, backends, parameters, units, thresholds, conditions,
requirements, comments, whitespace and line breaks), mutations of them and of the shipped rules
and fixtures, and special inputs (empty, only comments, NUL bytes, very long lines, deep
parentheses, huge numbers, thousands of lines of one priority number under conditions). Special
files go through `gracec fmt` and `gracec check` (`main(argv)`): non-UTF-8 files, a folder,
`/dev/zero`; `use "/dev/zero"` and `use "/"` run in a child process with 1 GiB of address space
and a time limit, because an unbounded read would take the machine's memory.

For each input: check gives a spec ("ok"), diagnostics, or a traceback; fmt gives text, a
GraceSyntaxError, or a traceback, and its text must be a fixed point (idempotent), keep every
comment and compile to the same hierarchy (spec without positions, or the same diagnostic codes).
Exit status 1 when any traceback or any broken law was seen.
"""

from __future__ import annotations

import argparse
import io
import random
import subprocess
import sys
import tempfile
import time
import traceback
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "lang"))

from grace_programs import comment_texts, fixed_registry, meaning, mutate, program  # noqa: E402

from gracelang.cli import main  # noqa: E402
from gracelang.compiler import analyze_source  # noqa: E402
from gracelang.errors import GraceSyntaxError  # noqa: E402
from gracelang.lang.formatter import format_source  # noqa: E402

SEEDS = [p.read_bytes().decode("utf-8", "replace") for p in sorted(ROOT.glob("rules/*.grace"))]
SEEDS += [
    p.read_bytes().decode("utf-8", "replace")
    for p in sorted(ROOT.glob("tests/lang/fixtures/**/*.grace"))
]
CHILD_LIMIT = """
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
from gracelang.compiler import analyze_source
a = analyze_source(sys.argv[1], "special.grace", base_dir=".")
print("diagnostics" if a.spec is None else "ok", [d.code for d in a.diagnostics])
"""


def special_texts() -> list[str]:
    s = "criterion s = stability.net()\npriority 1: s\n"
    return [
        "",
        "\n\n\t \n",
        "# only a comment",
        "# one\n\n# two\n   # three\n",
        "\x00",
        s + "\x00\n",
        "# \x00 in a comment\n" + s,
        'use "\x00"\n' + s,
        'use "x\udecb.grace"\n' + s,  # a lone surrogate, as a language client may send
        "criterion s\udecb = stability.net()\npriority 1: s\n",
        'criterion s = stability.net(x = "\x00")\npriority 1: s\n',
        s + "# " + "x" * 200_000 + "\n",
        "criterion s = stability.net(" + ", ".join(f"p{i} = {i}" for i in range(5000)) + ")\n",
        "priority 1: " + " and ".join(f"c{i}" for i in range(5000)) + "\n",
        "(" * 100_000,
        "criterion s = stability.net" + "(" * 50_000 + ")" * 50_000 + "\npriority 1: s\n",
        "priority " + "9" * 5000 + ": s\n" + s,
        "criterion s = stability.net(points = " + "9" * 5000 + ")\npriority 1: s\n",
        "optimize grace(samples = 1e999, sigma_rotation = -1e999 deg)\n" + s,
        s.replace("\n", "\r\n"),
        s.replace("\n", "\r"),
        "\ufeff" + s,
        "criterion s = stability.net()\u2028priority 1: s\n",
        "priority 1: s when " + "(" * 20_000 + 'task = "use"' + ")" * 20_000 + "\n" + s,
        "priority 1: s when " + " or ".join(f'kind = "k{i}"' for i in range(5000)) + "\n" + s,
        s + 'priority 2: s when task = "use"\n' * 3000,
        s + "".join(f'priority 2: s when kind = "k{i}"\n' for i in range(3000)),
        s + "priority 2: s >= 1e999 and s >= -0 and s >= " + "9" * 400 + "\n",
        s + 'require s when task = "a" and task = "b"\n' * 2000,
    ]


def run_text(text: str, registry: object, counts: Counter, failures: list[str]) -> None:
    """One input through check and fmt; counts outcomes, keeps a note of each failure."""
    try:
        analysis = analyze_source(text, "fuzz.grace", base_dir=ROOT / "rules", registry=registry)
        counts["check ok" if analysis.spec is not None else "check diagnostics"] += 1
    except Exception:
        counts["check traceback"] += 1
        failures.append(f"check traceback on {text[:200]!r}\n{traceback.format_exc()}")
    try:
        out = format_source(text, "fuzz.grace")
    except GraceSyntaxError:
        counts["fmt syntax error"] += 1
        return
    except Exception:
        counts["fmt traceback"] += 1
        failures.append(f"fmt traceback on {text[:200]!r}\n{traceback.format_exc()}")
        return
    counts["fmt ok"] += 1
    for law, holds in (
        ("not idempotent", lambda: format_source(out) == out),
        ("hierarchy changed", lambda: meaning(out, registry) == meaning(text, registry)),
        ("comments changed", lambda: comment_texts(out) == comment_texts(text)),
    ):
        try:
            kept = holds()
        except Exception:
            kept = False
        if not kept:
            counts[f"fmt {law}"] += 1
            failures.append(f"fmt {law} on {text[:300]!r}")


def run_cli(argv: list[str], counts: Counter, failures: list[str]) -> int:
    out, err = io.StringIO(), io.StringIO()
    try:
        code = main(argv, stdout=out, stderr=err)
    except BaseException:
        counts["cli traceback"] += 1
        failures.append(f"traceback from gracec {argv}\n{traceback.format_exc()}")
        return -1
    if "Traceback" in err.getvalue():
        counts["cli traceback"] += 1
        failures.append(f"traceback printed by gracec {argv}")
    counts[f"cli exit {code}"] += 1
    return code


def special_files(counts: Counter, failures: list[str]) -> list[str]:
    """Non-UTF-8 files, a folder and device files through `gracec fmt` and `gracec check`."""
    lines = []
    with tempfile.TemporaryDirectory() as folder:
        blobs = {
            "latin1.grace": "# café\npriority 1: s\n".encode("latin-1"),
            "bytes.grace": bytes(range(256)),
            "half_utf8.grace": "criterion é".encode()[:-1],
            "nul.grace": b"\x00" * 1000,
        }
        for name, data in blobs.items():
            (Path(folder) / name).write_bytes(data)
        paths = [str(Path(folder) / name) for name in blobs] + [folder, "/dev/zero", "/dev/null"]
        for path in paths:
            for command in ("fmt", "check"):
                if command == "check" and path == "/dev/zero":
                    continue  # the loader's bound is another branch's work: see the child below
                code = run_cli([command, path], counts, failures)
                lines.append(f"  gracec {command} {Path(path).name or path}: exit {code}")
            if path.endswith(".grace"):
                data = Path(path).read_bytes()
                assert data == blobs[Path(path).name], f"{path} was modified"
    return lines


def special_uses(counts: Counter, failures: list[str]) -> list[str]:
    """`use "/dev/zero"` and `use "/"` through check, each in a bounded child process."""
    lines = []
    for target in ("/dev/zero", "/"):
        text = f'use "{target}"\ncriterion s = stability.net()\npriority 1: s\n'
        try:
            done = subprocess.run(
                [sys.executable, "-c", CHILD_LIMIT, text],
                capture_output=True,
                text=True,
                timeout=120,
                env={"PYTHONPATH": str(ROOT), "PATH": ""},
            )
            crashed = "Traceback" in done.stderr or done.returncode != 0
            last = (
                (done.stderr.strip().splitlines() or [""])[-1] if crashed else done.stdout.strip()
            )
            verdict = f"TRACEBACK ({last})" if crashed else last
        except subprocess.TimeoutExpired:
            crashed, verdict = True, "TIMEOUT after 120 s"
        if crashed:
            counts["check traceback"] += 1
            failures.append(f'check of use "{target}": {verdict}')
        lines.append(f'  check of use "{target}": {verdict}')
    return lines


def main_fuzz() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=10_000, help="random inputs (specials extra)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    registry = fixed_registry()
    counts: Counter = Counter()
    failures: list[str] = []
    start = time.perf_counter()
    for text in special_texts():
        run_text(text, registry, counts, failures)
    rng = random.Random(args.seed)
    kinds: Counter = Counter()
    for _ in range(args.inputs):
        kind = rng.choices(["generated", "mutated", "mutated seed"], [4, 4, 2])[0]
        kinds[kind] += 1
        text = program(rng)
        if kind != "generated":
            text = mutate(rng, text if kind == "mutated" else rng.choice(SEEDS))
        run_text(text, registry, counts, failures)
    seconds = time.perf_counter() - start
    files = special_files(counts, failures)
    uses = special_uses(counts, failures)
    total = args.inputs + len(special_texts())
    print(
        f"fuzz_language: {total} inputs ({dict(kinds)} + {len(special_texts())} special), "
        f"seed {args.seed}, {seconds:.0f} s"
    )
    for law in ("traceback", "not idempotent", "hierarchy changed", "comments changed"):
        counts.setdefault(f"fmt {law}", 0)
    counts.setdefault("check traceback", 0)
    counts.setdefault("cli traceback", 0)
    for key in sorted(counts):
        print(f"  {key:<24} {counts[key]}")
    print("special files:", *files, sep="\n")
    print("special uses (bounded child process):", *uses, sep="\n")
    for note in failures[:10]:
        print("FAILURE:", note)
    bad = sum(v for k, v in counts.items() if "traceback" in k or "changed" in k or "idem" in k)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main_fuzz())
