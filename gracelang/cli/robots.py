"""`gracec robots`: the shipped robot descriptions, or a description file checked and shown."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.registry import EXIT_OK, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "robot",
        nargs="*",
        metavar="NAME|FILE",
        help="show these robots (a shipped name or a description file); all shipped ones if none",
    )


@command(
    "robots",
    "list the shipped robots, or check a robot description",
    "List the robot descriptions that come with gracelang: each one's name, joints, reach and "
    "gripper opening. Given names or description files (TOML, docs/own-robot.md), check each "
    "and show it: a bad description ends with exit code 2 and a message naming its file and key.",
    _arguments,
    epilog="examples:\n  gracec robots\n  gracec robots panda\n  gracec robots my_robot.toml",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """One line per robot; the files it uses under each one given by name or file."""
    from gracelang.robots import resolve_robot, shipped_names

    chosen = list(args.robot)
    robots = [resolve_robot(name) for name in chosen or shipped_names()]
    width = max((len(r.name) for r in robots), default=0) + 2
    if not chosen:
        print("shipped robots (a robot argument takes a name or a description file):", file=out)
    for robot in robots:
        g = robot.gripper
        print(
            f"  {robot.name:<{width}}{robot.arm.dof} joints  reach ≤ {robot.reach:.2f} m  "
            f"opening {g.max_opening * 1000:.0f} mm  {robot.summary}",
            file=out,
        )
        if chosen:
            print(f"  {'':<{width}}description: {robot.source}", file=out)
            print(
                f"  {'':<{width}}arm: {robot.arm.urdf} ({robot.arm.base_link} → "
                f"{robot.arm.tip_link})",
                file=out,
            )
            gripper = g.urdf if g.urdf is not None else "boxes"
            print(
                f"  {'':<{width}}gripper: {gripper}, TCP {g.tcp_depth * 1000:.1f} mm, "
                f"{len(g.joints)} finger joints",
                file=out,
            )
    if not chosen:
        print("your own robot: docs/own-robot.md; check it with gracec robots FILE", file=out)
    return EXIT_OK
