"""A rule-test suite's results: the table `gracec test` prints and JUnit XML for CI."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

from gracelang.ruletests.run import CaseOutcome, Suite


def suite_table(suite: Suite) -> str:
    """One row per run: verdict, file, case, seed, what happened, what failed; then a count."""
    rows = [["", "file", "case", "seed", "got", "seconds", "failed"]]
    for o in suite.outcomes:
        verdict = "PASS" if o.passed else ("ERROR" if o.error else "FAIL")
        why = o.error or "; ".join(o.failures)
        rows.append([verdict, o.case.file.name, o.case.name, str(o.seed), o.summary,
                     f"{o.seconds:.1f}", why])  # fmt: skip
    widths = [max(len(r[c]) for r in rows) for c in range(len(rows[0]) - 1)]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=False)) + "  " + r[-1]
             for r in rows]  # fmt: skip
    failed = len(suite.failed)
    lines.append(f"{len(suite.outcomes) - failed} passed, {failed} failed")
    return "\n".join(line.rstrip() for line in lines)


def write_junit(suite: Suite, path: str | Path) -> Path:
    """JUnit XML: one testsuite per test file, one testcase per (case, seed)."""
    by_file: dict[Path, list[CaseOutcome]] = defaultdict(list)
    for o in suite.outcomes:
        by_file[o.case.file].append(o)
    root = ET.Element("testsuites", tests=str(len(suite.outcomes)), failures=str(len(suite.failed)))
    for file, outcomes in by_file.items():
        failures = sum(bool(o.failures) and o.error is None for o in outcomes)
        errors = sum(o.error is not None for o in outcomes)
        node = ET.SubElement(root, "testsuite", name=str(file), tests=str(len(outcomes)),
                             failures=str(failures), errors=str(errors))  # fmt: skip
        for o in outcomes:
            name = f"{o.case.name} [seed {o.seed}]"
            case = ET.SubElement(node, "testcase", classname=file.stem, name=name,
                                 time=f"{o.seconds:.3f}")  # fmt: skip
            if o.error is not None:
                ET.SubElement(case, "error", message=o.error)
            elif o.failures:
                ET.SubElement(case, "failure", message="; ".join(o.failures)).text = o.summary
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path
