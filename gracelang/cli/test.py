"""`gracec test [PATH...]`: run the rule-file tests (TOML cases beside the rules)."""

from __future__ import annotations

import argparse
import os
from typing import TextIO

from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, EXIT_USAGE, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "paths",
        nargs="*",
        metavar="PATH",
        help="test files (.toml) or folders of them (default: the shipped rules' tests)",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=min(os.cpu_count() or 1, 4),
        help="processes that run the cases (default: one per core, at most 4)",
    )
    parser.add_argument("--fast", action="store_true", help="only the cases marked fast = true")
    parser.add_argument("--junit", metavar="FILE", help="also write the results as JUnit XML")


@command(
    "test",
    "run the tests of rules files",
    "Run rule-file tests: each case names a rules file, a scene (an object, a sentence to read "
    "the task from), seeds and what must happen (successes, the level the best grasp holds, the "
    "part it holds, no grasp). Every case and seed is a run of the main job, in worker "
    "processes. Prints a table; exits 1 if any case fails. Format: docs/rule-tests.md.",
    _arguments,
    epilog="examples:\n  gracec test rules/tests\n  gracec test --fast --junit results.xml\n"
    "  gracec test my_rules/tests/handover.toml --workers 2",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Read every case first (a bad file is a usage error), then run them all."""
    from gracelang import shipped_rules
    from gracelang.cli.common import one_torch_thread
    from gracelang.ruletests import (
        RuleTestError,
        find_test_files,
        load_cases,
        run_suite,
        suite_table,
        write_junit,
    )
    from gracelang.runner.display import Display

    if args.workers < 1:
        print("gracec test: error: --workers must be at least 1", file=err)
        return EXIT_USAGE
    try:
        files = find_test_files(args.paths or [shipped_rules.folder() / "tests"])
        cases = [case for path in files for case in load_cases(path)]
    except RuleTestError as e:
        print(f"gracec test: error: {e}", file=err)
        return EXIT_USAGE
    cases = [c for c in cases if c.fast or not args.fast]
    if not cases:
        print(
            "gracec test: error: no cases to run" + (" marked fast" if args.fast else ""), file=err
        )
        return EXIT_USAGE
    one_torch_thread()
    display = Display(err)
    total = sum(len(c.seeds) for c in cases)
    print(f"running {total} runs of {len(cases)} cases from {len(files)} files", file=err)
    suite = run_suite(
        cases, args.workers, lambda n, k, o: display.progress("  cases", n, k, o.case.name)
    )
    print(suite_table(suite), file=out)
    if args.junit:
        print(f"wrote {write_junit(suite, args.junit)}", file=out)
    return EXIT_DIAGNOSTICS if suite.failed else EXIT_OK
