"""`gracec scene NAME|PATH`: validate a scene, optionally build it and render it."""

from __future__ import annotations

import argparse
from typing import TextIO

from gracelang.cli.common import add_robot
from gracelang.cli.registry import EXIT_OK, command


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", metavar="NAME|PATH")
    parser.add_argument("--png", help="write a picture of the scene here")
    parser.add_argument("--grasps", help="grasps.npz of a run (transforms, utility) to draw")
    parser.add_argument(
        "--check",
        action="store_true",
        help="also build it: does it settle, is the robot clear, are the targets seen",
    )
    add_robot(parser)


@command(
    "scene",
    "validate and render a scene",
    "Validate a scene (built-in name or .toml path): its form, then in simulation whether it "
    "settles, the robot is clear and the targets are seen. Optionally render it to a PNG with "
    "grasps coloured by score (red low, blue high).",
    _arguments,
    epilog="examples: gracec scene shelf --check --png shelf.png --grasps runs/LAST/grasps.npz; "
    "gracec scene shelf --check --robot ur5e_2f85 (is the UR5e clear at its home?)",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Describe, optionally check in simulation, and render a scene."""
    from gracelang.runner.scene import scene_command

    print(scene_command(args.scene, args.png, args.grasps, args.check, args.robot), file=out)
    return EXIT_OK
