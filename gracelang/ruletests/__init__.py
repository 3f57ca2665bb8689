"""Tests for rule files: cases in TOML beside the rules (spec.py), run as main jobs in worker
processes (run.py), reported as a table and JUnit XML (report.py); `gracec test` drives them."""

from gracelang.ruletests.report import suite_table, write_junit
from gracelang.ruletests.run import CaseOutcome, Suite, run_case, run_suite
from gracelang.ruletests.spec import RuleCase, RuleTestError, find_test_files, load_cases

__all__ = [
    "CaseOutcome",
    "RuleCase",
    "RuleTestError",
    "Suite",
    "find_test_files",
    "load_cases",
    "run_case",
    "run_suite",
    "suite_table",
    "write_junit",
]
