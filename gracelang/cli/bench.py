"""`gracec bench EXPERIMENT`: rerun one of the paper's experiments, resumably."""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

from gracelang import shipped_rules
from gracelang.cli.common import add_robot, one_torch_thread
from gracelang.cli.registry import EXIT_OK, command
from gracelang.experiments.grid import EXPERIMENTS


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("experiment", choices=tuple(EXPERIMENTS))
    parser.add_argument(
        "--scenes",
        nargs="+",
        help="default: the experiment's (shelf, diner; generalize: the held-out generated "
        "scenes; targets, engines: builtin). 'builtin' is every shipped scene, FAMILY:FIRST-LAST "
        "a seed range of a generated family (gen-shelf:0-9: seeds 0 to 9)",
    )
    parser.add_argument(
        "--targets",
        nargs="+",
        help="only these target objects (default or 'all': every target of every scene)",
    )
    parser.add_argument("--seeds", type=int, help="seeds 0..N-1 (default: the experiment's)")
    parser.add_argument(
        "--first-seed",
        type=int,
        default=0,
        help="start the seeds here (--seeds 3 --first-seed 10: seeds 10, 11, 12), e.g. to keep "
        "the seeds looked at while designing a scene apart from the ones reported",
    )
    parser.add_argument("--workers", type=int, default=1, help="local worker processes")
    parser.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="run on Ray: 'local' or a cluster address (pip install 'gracelang[ray]')",
    )
    parser.add_argument(
        "--out", help="results folder (default: bench/EXPERIMENT, bench/EXPERIMENT-ROBOT)"
    )
    parser.add_argument("--rules", help="one rules file instead of the experiment's")
    parser.add_argument(
        "--without",
        nargs="+",
        default=(),
        metavar="CRITERION",
        help="drop these criteria from every hierarchy",
    )
    parser.add_argument("--methods", nargs="+", metavar="LABEL", help="only these methods")
    parser.add_argument("--top", type=int, help="grasps executed per trial (default: 10)")
    parser.add_argument("--retry-failed", action="store_true", help="rerun failed trials")
    add_robot(parser)


@command(
    "bench",
    "rerun the paper's experiments",
    "Run (or resume) one of the paper's experiments: trials are appended to a results file as "
    "they finish, then a markdown table and PNG plots are written. See docs/experiments.md. "
    "`engines` judges each executed grasp again in PyBullet and in MuJoCo and reports their "
    "agreement: the judge there is the floating hand on the target object alone, not the arm "
    "in the scene (docs/engines.md).",
    _arguments,
    epilog="examples: gracec bench samples --seeds 3 --workers 2; "
    "gracec bench generalize --scenes gen-shelf:0-9 gen-table:0-9; gracec bench targets; "
    "gracec bench targets --robot ur5e_2f85 (results in bench/targets-ur5e_2f85); "
    "gracec bench engines --scenes gen-shelf:960-962",
)
def run(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    """Run or resume an experiment; print where its table and plots went."""
    from gracelang.experiments.sweep import run_experiment

    one_torch_thread()
    result = run_experiment(
        args.experiment,
        scenes=args.scenes,
        seeds=_seeds(args.experiment, args.seeds, args.first_seed),
        targets=args.targets,
        workers=args.workers,
        ray=args.ray,
        out=args.out,
        rules=shipped_rules.resolve(args.rules) if args.rules else None,
        without=tuple(args.without),
        methods=args.methods,
        top=args.top,
        retry_failed=args.retry_failed,
        command=" ".join(["gracec", *sys.argv[1:]]),
        robot=args.robot,
    )
    for name, path in result.files.items():
        print(f"{name}: {path}", file=out)
    print(
        f"{result.ran} trials in {result.seconds:.1f} s (trials summed "
        f"{result.trial_seconds:.1f} s), {result.resumed} resumed, {result.failed} failed",
        file=out,
    )
    return EXIT_OK


def _seeds(experiment: str, count: int | None, first: int) -> int | list[int] | None:
    """`--seeds N --first-seed S` as the seeds themselves; None: the experiment's default."""
    if not first:
        return count
    return list(range(first, first + (count or EXPERIMENTS[experiment].seeds)))
