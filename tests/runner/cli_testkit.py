"""What the runner's command tests share: `gracec` through `main(argv)`, and small rule files
(clearance and reach, one or two cheap outer steps) that keep a full job to a few seconds."""

from __future__ import annotations

import io

from gracelang.cli import main

CRITERIA = """
criterion clear = collision.boxes(clearance = 2.5 mm)
criterion reach = execution.reach()
"""
CLEAR_FIRST = "priority 1: clear\npriority 2: reach\n"
REACH_FIRST = "priority 1: reach\npriority 2: clear\n"


def small_rules(samples: int, priorities: str = CLEAR_FIRST) -> str:
    """A rules file of the two criteria in the given order, optimizing `samples` grasps."""
    optimize = f"optimize grace(samples = {samples}, steps = 1, inner_steps = 1, perturbations = 2)"
    return CRITERIA + priorities + optimize + "\n"


def run(*argv: str) -> tuple[int, str, str]:
    """`gracec ARGV`: the exit code, stdout and stderr."""
    out, err = io.StringIO(), io.StringIO()
    return main(list(argv), stdout=out, stderr=err), out.getvalue(), err.getvalue()
