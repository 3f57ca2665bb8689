"""`gracec train stability --robot NAME|FILE`: stability.net's weights for a robot's gripper."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path
from typing import TextIO

from gracelang.cli.common import _robot, one_torch_thread
from gracelang.cli.registry import EXIT_OK, EXIT_USAGE, command
from gracelang.training.budget import add_budget_arguments, budget_of


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("what", choices=("stability",), help="what to train: stability.net")
    parser.add_argument(
        "--robot",
        type=_robot,
        required=True,
        metavar="NAME|FILE",
        help="the robot whose gripper to train for: a shipped one (gracec robots) or a "
        "description file (docs/own-robot.md)",
    )
    add_budget_arguments(parser)
    parser.add_argument(
        "--out",
        type=Path,
        metavar="FOLDER",
        help="write the weights here (default: the user cache, where stability.net finds them)",
    )
    parser.add_argument(
        "--engine",
        default="pybullet",
        metavar="pybullet|mujoco",
        help="the floating hand's physics engine (default: pybullet, the shipped weights'; "
        "mujoco: pip install 'gracelang[mujoco]')",
    )
    parser.add_argument(
        "--label",
        default="held",
        metavar="held|firm",
        help="what a label of 1 asks of the floating hand: held through the shake (default, the "
        "Panda's shipped weights'), or firm: held without turning 15° or sliding 1 cm in the grip",
    )
    parser.add_argument(
        "--data",
        type=Path,
        metavar="FOLDER",
        help="keep the labelled chunks here (default: in the user cache; a rerun resumes)",
    )


@command(
    "train",
    "train stability.net for a robot's gripper",
    "Label grasps with the robot's gripper alone (a floating hand: in, close, shake) on the "
    "training objects, train stability.net's network on the CPU and measure it on object kinds "
    "it never saw. The weights are kept under the gripper's content hash in the user cache "
    "($GRACELANG_CACHE, else $XDG_CACHE_HOME/gracelang, else ~/.cache/gracelang), where "
    "stability.net finds them for every robot with that gripper; the Panda's and the Robotiq "
    "2F-85's ship with gracelang. With the defaults it takes under 15 minutes on 2 cores "
    "(8.7 measured for the 2F-85 with another job running); an interrupted run resumes its "
    "labelling. stability.antipodal needs no training.",
    _arguments,
    epilog="examples:\n  gracec train stability --robot my_robot.toml\n"
    "  gracec train stability --robot ur5e_2f85 --train 40 --epochs 2   # a quick look\n"
    "  gracec train stability --robot ur5e_2f85 --engine mujoco   # labelled in MuJoCo",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Label, train, measure, keep (gracelang.training.robot_weights); progress on `out`."""
    from gracelang.training.label import ENGINES, LABELS  # the simulator once a run starts
    from gracelang.training.robot_weights import train_gripper

    if args.engine not in ENGINES:
        print(f"error: --engine must be one of {', '.join(ENGINES)}", file=err)
        return EXIT_USAGE
    if args.label not in LABELS:
        print(f"error: --label must be one of {', '.join(LABELS)}", file=err)
        return EXIT_USAGE
    one_torch_thread()
    with contextlib.redirect_stdout(out):
        train_gripper(args.robot, budget_of(args), args.out, args.data, args.engine, args.label)
    return EXIT_OK
