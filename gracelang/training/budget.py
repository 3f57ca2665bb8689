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


# each option of `Budget` but the seed, and its help ({} is the default)
_OPTIONS = (
    ("train", "training object instances (default {})"),
    ("heldout", "held-out-kind instances, measured only (default {})"),
    ("grasps", "grasps labelled per instance (default {})"),
    ("epochs", "training epochs (default {})"),
    ("workers", "labelling processes (default {}; 0: this one)"),
)


def add_budget_arguments(parser: argparse.ArgumentParser) -> None:
    """The budget's options, with the defaults of `Budget`."""
    b = Budget()
    for name, text in _OPTIONS:
        default = getattr(b, name)
        parser.add_argument(
            f"--{name}", type=int, default=default, metavar="N", help=text.format(default)
        )
    parser.add_argument("--seed", type=int, default=b.seed, help="seed of every random choice")


def budget_of(args: argparse.Namespace) -> Budget:
    return Budget(args.train, args.heldout, args.grasps, args.epochs, args.workers, args.seed)
