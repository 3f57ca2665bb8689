"""How much `gracec train stability` labels and trains, as options; light (no numerical stack),
so the command's `--help` stays instant."""

from __future__ import annotations

import argparse
from dataclasses import dataclass


@dataclass(frozen=True)
class Budget:
    """How much data and training; the defaults fit 15 minutes on 2 cores (8.7 measured for the
    2F-85 with another job running: docs/stability.md, Another gripper)."""

    train: int = 200  # training-kind object instances
    heldout: int = 30  # held-out-kind object instances, for the reported figures only
    grasps: int = 40  # per instance
    epochs: int = 8
    workers: int = 2
    seed: int = 0


def add_budget_arguments(parser: argparse.ArgumentParser) -> None:
    """The budget's options, with the defaults of `Budget`."""
    b = Budget()
    parser.add_argument(
        "--train",
        type=int,
        default=b.train,
        metavar="N",
        help=f"training object instances (default {b.train})",
    )
    parser.add_argument(
        "--heldout",
        type=int,
        default=b.heldout,
        metavar="N",
        help=f"held-out-kind instances, measured only (default {b.heldout})",
    )
    parser.add_argument(
        "--grasps",
        type=int,
        default=b.grasps,
        metavar="N",
        help=f"grasps labelled per instance (default {b.grasps})",
    )
    parser.add_argument(
        "--epochs",
        type=int,
        default=b.epochs,
        metavar="N",
        help=f"training epochs (default {b.epochs})",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=b.workers,
        metavar="N",
        help=f"labelling processes (default {b.workers}; 0: this one)",
    )
    parser.add_argument("--seed", type=int, default=b.seed, help="seed of every random choice")


def budget_of(args: argparse.Namespace) -> Budget:
    return Budget(args.train, args.heldout, args.grasps, args.epochs, args.workers, args.seed)
