"""What several commands share: printing diagnostics, the torch thread setting, --min-level,
--robot."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING, TextIO

from gracelang.compiler.frontend import Analysis
from gracelang.robots import DEFAULT_ROBOT

if TYPE_CHECKING:
    from gracelang.compiler.ir import HierarchySpec
from gracelang.lang.diagnostics import render_all


def report_diagnostics(analysis: Analysis, err: TextIO) -> None:
    """Every diagnostic of `analysis`, rendered with its source line and caret, on `err`."""
    if analysis.diagnostics:
        print(render_all(analysis.diagnostics, analysis.sources), file=err)


def one_torch_thread() -> None:
    """The criteria run many small tensor operations: on a shared 2-core machine one torch
    thread is 3-4x faster than two (benchmarks/bench_criteria.py --threads). GRACE_THREADS
    overrides."""
    import torch

    torch.set_num_threads(int(os.environ.get("GRACE_THREADS", "1")))


def add_min_level(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--min-level",
        type=int,
        default=1,
        metavar="N",
        help="execute only grasps whose priorities 1..N all hold; if none does, execute nothing "
        "and exit 4 (default: 1, the first priority)",
    )


def _robot(value: str) -> str:
    """--robot's value as the context names it (a shipped name, else the file's path), its
    description checked at argument time: a bad one is a usage error with the loader's message."""
    from gracelang.robots import RobotError, robot_key

    try:
        return robot_key(value)
    except RobotError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def add_robot(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--robot",
        type=_robot,
        default=DEFAULT_ROBOT,
        metavar="NAME|FILE",
        help="the robot the criteria model: a shipped one (gracec robots) or a description "
        "file (docs/own-robot.md); default: panda. The simulator executes with the same robot",
    )


def executes(robot: str, execute: bool, err: TextIO) -> bool:
    """Whether a run asked to `execute` does: the simulator builds the robot from its
    description's URDFs, so a gripper described by its boxes alone (no `gripper.urdf`) is
    optimized for and not executed, which is said on `err`."""
    from gracelang.robots import resolve_robot

    if execute and resolve_robot(robot).gripper.urdf is None:
        print(
            f"gracec: note: --robot {robot}: the gripper has no URDF for the simulator; the "
            "grasps are optimized and not executed (as with --no-execute)",
            file=err,
        )
        return False
    return execute


def check_min_level(args: argparse.Namespace, spec: HierarchySpec, err: TextIO) -> bool:
    """--min-level within 1..the file's number of levels; else a usage error on `err`."""
    levels = len(spec.levels)
    if 1 <= args.min_level <= levels:
        return True
    print(
        f"gracec: error: --min-level {args.min_level}: the rules have levels 1 to {levels}",
        file=err,
    )
    return False
