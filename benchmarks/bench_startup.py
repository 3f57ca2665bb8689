"""Wall time of the commands that only read text, as a user runs them (a fresh process each).

Target: `gracec check rules/*.grace` and `gracec --help` within 0.3 s, median of 10.
Run: python benchmarks/bench_startup.py [--repeats 10]
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import machine, median_seconds

ROOT = Path(__file__).parents[1]
RULES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "rules").glob("*.grace"))
COMMANDS = {
    "gracec --help": ["--help"],
    "gracec check rules/*.grace": ["check", *RULES],
    "gracec explain rules/handover.grace": ["explain", "rules/handover.grace"],
    "gracec backends": ["backends"],
}


def gracec(argv: list[str]) -> None:
    """`gracec ARGV` as the console script runs it (its own interpreter, no warm imports)."""
    command = [sys.executable, "-c", "from gracelang.cli import main; raise SystemExit(main())"]
    subprocess.run([*command, *argv], cwd=ROOT, capture_output=True, check=False)


def median_cpu_seconds(argv: list[str], repeats: int) -> float:
    """Median CPU time (user + system) of the child: what the wall time is on an idle machine,
    and unlike it, not inflated when other work shares the cores."""
    times = []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        gracec(argv)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        times.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=10)
    args = parser.parse_args()
    print(machine())
    baseline = median_seconds(lambda: subprocess.run([sys.executable, "-c", "pass"]), args.repeats)
    print(f"python -c pass (interpreter start): {baseline:.3f} s")
    print(f"median of {args.repeats} runs, after one warm-up: wall, CPU (user + system)")
    for label, argv in COMMANDS.items():
        seconds = median_seconds(lambda a=argv: gracec(a), args.repeats, warmup=True)
        cpu = median_cpu_seconds(argv, args.repeats)
        print(f"  {label:<38} {seconds:.3f} s   {cpu:.3f} s")


if __name__ == "__main__":
    main()
