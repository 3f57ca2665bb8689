"""`gracec rank RULES --grasps FILE --scene NAME`: another tool's grasps ranked under a hierarchy,
optionally refined with GRaCE-OPT and executed."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from gracelang import shipped_rules
from gracelang.cli.common import (
    add_min_level,
    add_robot,
    check_min_level,
    executes,
    one_torch_thread,
    report_diagnostics,
)
from gracelang.cli.registry import EXIT_DIAGNOSTICS, EXIT_OK, EXIT_REFUSED, EXIT_USAGE, command
from gracelang.cli.run import OPTIMIZER_FLAGS
from gracelang.compiler.frontend import analyze_file
from gracelang.io.catalog import FORMATS, WRITABLE
from gracelang.schema.check import check_values
from gracelang.schema.methods import METHODS, method_owner

if TYPE_CHECKING:
    from gracelang.runner import RankOutcome


def _arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rules", metavar="RULES.grace")
    parser.add_argument("--grasps", required=True, metavar="FILE", help="the grasp file to rank")
    parser.add_argument(
        "--format", choices=tuple(FORMATS), help="the file's format (default: guessed from it)"
    )
    parser.add_argument(
        "--trusted",
        action="store_true",
        help="allow a format that stores pickles (Contact-GraspNet's .npz): loading one runs "
        "code from the file",
    )
    parser.add_argument(
        "--camera-pose",
        metavar="FILE",
        help="4×4 pose in the world of the frame the file's poses are in (.npy, .json or "
        "text); required for Contact-GraspNet (OpenCV camera axes)",
    )
    parser.add_argument(
        "--scene", required=True, help="built-in scene (shelf, diner, box, bowl) or a .toml path"
    )
    parser.add_argument("--object", help="target object in the scene (default: the scene's)")
    parser.add_argument("--top", type=int, default=10, help="grasps shown and executed (10)")
    parser.add_argument("--out", help="run folder (default: a new folder under runs/)")
    parser.add_argument(
        "--export", choices=WRITABLE, help="also write the ranked grasps in this format"
    )
    parser.add_argument(
        "--refine",
        action="store_true",
        help="run the optimizer from the best --samples (default 50) ranked grasps",
    )
    parser.add_argument(
        "--method", choices=tuple(METHODS), help="the refining optimizer (default: grace)"
    )
    for name, help_text in OPTIMIZER_FLAGS.items():
        parser.add_argument(f"--{name.replace('_', '-')}", type=int, help=help_text)
    parser.add_argument("--execute", action="store_true", help="execute the top grasps")
    add_min_level(parser)
    add_robot(parser)
    parser.add_argument(
        "--keep-order",
        action="store_true",
        help="execute in the file's order instead of by U (to compare with the tool's ranking)",
    )


@command(
    "rank",
    "rank, refine and execute another tool's grasps",
    "Read grasps from another tool (ACRONYM, GraspGen, Contact-GraspNet, graspnetAPI, 4×4 "
    "matrices, CSV), perceive the scene as `gracec run` does, evaluate every grasp under "
    "RULES.grace and print them ranked by U with each criterion's p, the levels they hold and "
    "the criterion that fails first. Writes grasps.npz (and --export FORMAT) into a run folder.",
    _arguments,
    epilog="example: gracec rank rules/sec.grace --grasps grasps.yaml --scene shelf --refine "
    "--execute",
)
def rank(args: argparse.Namespace, out: TextIO, err: TextIO) -> int:
    args.rules = shipped_rules.resolve(args.rules)  # a path, or a shipped name: `handover`
    analysis = analyze_file(args.rules)
    report_diagnostics(analysis, err)
    if analysis.spec is None:
        return EXIT_DIAGNOSTICS
    if args.keep_order and args.refine:
        print("gracec rank: error: --keep-order executes the file's grasps; --refine replaces "
              "them: give one of the two", file=err)  # fmt: skip
        return EXIT_USAGE
    if args.export and FORMATS[args.export].camera_frame and not args.camera_pose:
        print(f"gracec rank: error: --export {args.export} needs --camera-pose", file=err)
        return EXIT_USAGE
    method = args.method or analysis.spec.optimize.method
    given = {name: getattr(args, name) for name in OPTIMIZER_FLAGS}
    overrides = check_values(
        METHODS[method], {k: v for k, v in given.items() if v is not None}, method_owner(method)
    )  # a bad value: ParameterError, exit 2
    if not check_min_level(args, analysis.spec, err):
        return EXIT_USAGE

    from gracelang.runner import Display, RankRequest, run_rank

    one_torch_thread()
    request = RankRequest(
        rules=Path(args.rules),
        grasps=Path(args.grasps),
        scene=args.scene,
        format=args.format,
        trusted=args.trusted,
        camera_pose=Path(args.camera_pose) if args.camera_pose else None,
        target=args.object,
        top=args.top,
        keep_order=args.keep_order,
        refine=args.refine,
        execute=executes(args.robot, args.execute, err),
        export=args.export,
        out=Path(args.out) if args.out else None,
        method=args.method,
        overrides=overrides,
        min_level=args.min_level,
        robot=args.robot,
    )
    outcome = run_rank(request, Display(err))
    print(_summary(outcome, args.top), file=out)
    return EXIT_REFUSED if outcome.report.refusal else EXIT_OK


def _summary(outcome: RankOutcome, top: int) -> str:
    """The ranked table (and the refined one), what was executed, the times and the files."""
    from gracelang.explanation.ranked_table import ranked_table

    report, ranking, ran = outcome.report, outcome.ranking, outcome.executed_from
    by_rank = {g.rank: g.category for g in report.executed}
    lines = [f"{report.files['source']} under {report.rules} on {report.scene} / {report.target}"]
    if ranking is not None:
        held = int((ranking.ranked.level_satisfied >= 1).sum())
        lines += [
            f"{len(ranking.ranked)} grasps, {held} satisfy priority 1; ranked by U:",
            ranked_table(ranking.ranked, ranking.order, top, by_rank if ran == "rank" else None),
        ]
    if outcome.refined is not None:
        lines += [f"refined ({ran}):", ranked_table(outcome.refined, None, top, by_rank)]
    if ran == "file" and report.executed:
        lines.append(
            "executed in the file's order: "
            + ", ".join(f"#{g.rank} {g.category}" for g in report.executed)
        )
    if report.no_grasp_reason:
        lines.append(f"no grasp: {report.no_grasp_reason}")
    elif report.refusal:
        lines.append(f"refused: {report.refusal}")
    elif report.executed:
        done = f"{report.successes} succeeded ({report.firm_successes} firm)"
        lines.append(f"executed {len(report.executed)} ({ran}): {done}")
    lines.append("time: " + ", ".join(f"{k} {v:.2f} s" for k, v in report.timings.items()))
    lines.append("wrote: " + ", ".join(v for k, v in report.files.items() if k != "source"))
    return "\n".join(lines)
